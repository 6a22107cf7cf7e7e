# DDS Security with real processes over real DDS (issue 17): rogue peers against a secured
# bridge, supervisor and controller. The PKI is made in the test by talus-security init.
# RUN_SERIAL: every 1 kHz sample and command is encrypted and signed; beside other real-time
# tests on a 2-core host the armed system trips on stale samples, which is not what is tested.
talus_add_gtest(talus_security_rogue_test
  SOURCES rogue_peer_test.cpp secured_demo_test.cpp
  LIBS talus_test_support talus_security_documents talus_trialfile
  LABELS integration
  RUN_SERIAL)
add_dependencies(talus_security_rogue_test
  talus-security talus-bridge talus-supervisor talus-test-controller talus-arm talus-status talus-launch
  talus-controller talus-record)
if(TARGET talus-dashboard)
  add_dependencies(talus_security_rogue_test talus-dashboard)
endif()
