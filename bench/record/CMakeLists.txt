# bench/record: talus-record under load. Prints numbers; asserts nothing.
#   talus-record-bench --duration 3600      every topic at 1 kHz for an hour
if(NOT TARGET talus-record)
  return()  # recorder/ left out of the build
endif()
add_executable(talus-record-bench record_bench.cpp ${PROJECT_SOURCE_DIR}/tests/support/contract_samples.cpp)
target_include_directories(talus-record-bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/support)
target_link_libraries(talus-record-bench PRIVATE talus_trialfile talus_runtime)
target_compile_definitions(talus-record-bench PRIVATE TALUS_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
add_dependencies(talus-record-bench talus-record)
