# DDS Security with real processes over real DDS (issue 17): rogue peers against a secured
# bridge, supervisor and controller. The PKI is made in the test by talus-security init.
talus_add_gtest(talus_security_rogue_test
  SOURCES rogue_peer_test.cpp
  LIBS talus_test_support talus_security_documents
  LABELS integration)
add_dependencies(talus_security_rogue_test
  talus-security talus-bridge talus-supervisor talus-test-controller talus-arm talus-status)
