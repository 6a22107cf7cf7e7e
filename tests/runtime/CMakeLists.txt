talus_add_gtest(talus_runtime_test
  SOURCES config_test.cpp loop_test.cpp origin_test.cpp receive_buffer_test.cpp realtime_test.cpp
  LIBS talus_runtime
  LABELS unit)

talus_add_gtest(talus_launch_session_test
  SOURCES session_test.cpp
  LIBS talus_launch_session
  LABELS unit)
