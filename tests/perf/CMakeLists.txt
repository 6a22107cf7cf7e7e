# Performance properties that are not timings: the 1 kHz paths allocate nothing.
talus_add_gtest(talus_allocation_test
  SOURCES allocation_test.cpp contract_take_test.cpp
  LIBS talus_bridge_core talus_controller_core talus_msgs talus_alloc_counter
  LABELS unit)

# ./talus bench --quick: every section on real processes (about a minute; run alone so that
# its CPU hogs do not starve the real-time tests beside it).
if(EXISTS ${PROJECT_SOURCE_DIR}/bench/system/CMakeLists.txt)  # talus-bench is defined after tests/
  talus_add_gtest(talus_bench_smoke_test
    SOURCES bench_smoke_test.cpp
    LIBS talus_test_support nlohmann_json::nlohmann_json
    LABELS integration
    RUN_SERIAL)
  add_dependencies(talus_bench_smoke_test talus-bench)
endif()
