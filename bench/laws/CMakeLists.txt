# talus-bench-laws: per-law step time and offline rig throughput (Google Benchmark).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(talus-bench-laws laws_bench.cpp)
  target_link_libraries(talus-bench-laws PRIVATE talus_controller_core talus_bridge_core benchmark::benchmark)
else()
  message(STATUS "libbenchmark-dev not found: talus-bench-laws is not built")
endif()
