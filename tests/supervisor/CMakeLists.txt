# Supervisor tests: the state machine transition by transition (against docs/safety.md), every
# limit, the configuration and the event log (unit); real processes over DDS (integration).
add_executable(talus-test-controller test_controller.cpp)
target_link_libraries(talus-test-controller PRIVATE talus_runtime)

talus_add_gtest(talus_safety_test
  SOURCES state_machine_test.cpp monitor_test.cpp checks_test.cpp requests_test.cpp config_and_log_test.cpp policy_test.cpp
    status_pacer_test.cpp
  LIBS talus_supervisor_app
  LABELS unit)

# RepeatedArming judges the tracking one stride after each of 20 armings at 1 kHz: alone.
talus_add_gtest(talus_supervisor_process_test
  SOURCES supervisor_process_test.cpp
  LIBS talus_test_support talus_safety nlohmann_json::nlohmann_json
  LABELS integration
  SERIAL_FILTER "RepeatedArming.*")
add_dependencies(talus_supervisor_process_test
  talus-bridge talus-supervisor talus-test-controller talus-arm talus-disarm talus-reset talus-estop talus-status)
if(TARGET talus-controller)
  add_dependencies(talus_supervisor_process_test talus-controller)
endif()
