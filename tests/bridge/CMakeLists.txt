talus_add_gtest(talus_output_gate_test SOURCES output_gate_test.cpp LIBS talus_backend LABELS unit)

talus_add_gtest(talus_bridge_process_test
  SOURCES bridge_process_test.cpp
  LIBS talus_test_support talus_runtime
  LABELS integration)
add_dependencies(talus_bridge_process_test talus-bridge)

# udp and replay backends (docs/udp-frames.md, docs/backends/udp.md, docs/backends/replay.md)
talus_add_gtest(talus_udp_frames_test SOURCES udp_frames_test.cpp LIBS talus_backend LABELS unit)
talus_add_gtest(talus_udp_backend_test SOURCES udp_backend_test.cpp LIBS talus_backend LABELS unit)
talus_add_gtest(talus_udp_end_to_end_test
  SOURCES udp_end_to_end_test.cpp
  LIBS talus_test_support talus_runtime
  LABELS integration)
add_dependencies(talus_udp_end_to_end_test talus-bridge talus-udp-emulator)
talus_add_gtest(talus_replay_backend_test SOURCES replay_backend_test.cpp LIBS talus_backend LABELS unit)
talus_add_gtest(talus_replay_process_test
  SOURCES replay_process_test.cpp
  LIBS talus_test_support talus_runtime talus_backend
  LABELS integration)
add_dependencies(talus_replay_process_test talus-bridge)
if(TARGET talus-record)  # record -> replay round trip through the real programs
  add_dependencies(talus_replay_process_test talus-record)
endif()
talus_add_gtest(talus_replay_mcap_test SOURCES replay_mcap_test.cpp LIBS talus_backend talus_trialfile talus_runtime LABELS unit)
talus_add_gtest(talus_udp_config_test
  SOURCES udp_config_test.cpp
  LIBS talus_test_support talus_runtime
  LABELS integration)
add_dependencies(talus_udp_config_test talus-bridge)
talus_add_gtest(talus_udp_emulator_test
  SOURCES udp_emulator_test.cpp
  LIBS talus_test_support talus_backend
  LABELS integration)
add_dependencies(talus_udp_emulator_test talus-udp-emulator)
