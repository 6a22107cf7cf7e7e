# talus-controller: the pure pieces of the process (unit) and the process over DDS (integration).
talus_add_gtest(talus_controller_app_test
  SOURCES law_requests_test.cpp spring_guard_test.cpp
  LIBS talus_controller_core
  LABELS unit)

# SELECT_LAW takes effect only once the real supervisor accepts it.
talus_add_gtest(talus_law_selection_test
  SOURCES law_selection_process_test.cpp
  LIBS talus_test_support talus_runtime
  LABELS integration)
add_dependencies(talus_law_selection_test talus-controller talus-supervisor)
