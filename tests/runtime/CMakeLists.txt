talus_add_gtest(talus_runtime_test
  SOURCES config_test.cpp loop_test.cpp origin_test.cpp receive_buffer_test.cpp realtime_test.cpp limits_test.cpp
          teardown_test.cpp heartbeat_test.cpp child_process_test.cpp spsc_ring_test.cpp
  LIBS talus_runtime
  LABELS unit)

talus_add_gtest(talus_launch_session_test
  SOURCES session_test.cpp
  LIBS talus_launch_session
  LABELS unit)

# The cross-file current-limit check as the real processes start (issue 13 item 5).
talus_add_gtest(talus_limits_process_test
  SOURCES limits_process_test.cpp
  LIBS talus_test_support talus_runtime
  LABELS integration)
add_dependencies(talus_limits_process_test talus-bridge talus-controller talus-supervisor)

# Its own binary: talus_heap_count replaces the program's operator new.
talus_add_gtest(talus_heap_count_test
  SOURCES heap_count_test.cpp
  LIBS talus_heap_count
  LABELS unit)

# The 1 kHz loop's hand-over to a writer thread, over real DDS; talus_heap_count counts the
# loop thread's own allocations.
talus_add_gtest(talus_deferred_writer_test
  SOURCES deferred_writer_test.cpp
  LIBS talus_heap_count talus_test_support talus_runtime
  LABELS integration)
