add_executable(talus-contract-probe contract_probe.cpp)
target_link_libraries(talus-contract-probe PRIVATE talus_test_support talus_runtime)

talus_add_gtest(talus_integration_test
  SOURCES contract_exchange_test.cpp
  LIBS talus_test_support
  LABELS integration)
add_dependencies(talus_integration_test talus-contract-probe)

# Reliable writers' history reaches the recorder, never a consumer (shipped profiles).
talus_add_gtest(talus_late_joiner_test
  SOURCES late_joiner_test.cpp
  LIBS talus_test_support talus_runtime
  LABELS integration)

# A process restarted after a crash takes new shared-memory ports and hears its peers.
talus_add_gtest(talus_crash_restart_test
  SOURCES crash_restart_test.cpp
  LIBS talus_test_support talus_runtime
  LABELS integration)
add_dependencies(talus_crash_restart_test talus-status)

# A KEEP_LAST-1 consumer reader fed by two writers keeps working (Fast DDS 2.9.1 counter assert).
talus_add_gtest(talus_two_writers_test
  SOURCES two_writers_test.cpp
  LIBS talus_test_support talus_runtime
  LABELS integration)

# Distributed lockstep run == talus-sim --rig (thesis issue: "the same heel trajectory to 1e-9 m").
talus_add_gtest(talus_lockstep_equivalence_test
  SOURCES lockstep_equivalence_test.cpp
  LIBS talus_test_support talus_runtime talus_trialfile
  LABELS integration)
add_dependencies(talus_lockstep_equivalence_test talus-sim talus-bridge talus-controller)

# The operator's trial session: e-stop, reset, re-arm three times in one launch and one recording.
talus_add_gtest(talus_trial_session_test
  SOURCES trial_session_test.cpp
  LIBS talus_test_support talus_runtime talus_trialfile
  LABELS integration
  LOCK talus_full_rig)
add_dependencies(talus_trial_session_test talus-launch talus-bridge talus-controller talus-supervisor talus-record
  talus-arm talus-reset talus-estop)

# The cable rig end to end over DDS (issue 19): ./talus demo --rig cable for 12 s. Four 1 kHz
# processes: run alone.
talus_add_gtest(talus_cable_rig_test
  SOURCES cable_rig_test.cpp
  LIBS talus_test_support talus_runtime talus_launch_session talus_trialfile nlohmann_json::nlohmann_json
  LABELS integration
  RUN_SERIAL)
add_dependencies(talus_cable_rig_test talus-launch talus-bridge talus-controller talus-supervisor talus-record talus-sim)
