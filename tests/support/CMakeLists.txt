add_library(talus_test_support STATIC child_process.cpp contract_samples.cpp)
target_include_directories(talus_test_support PUBLIC .)
target_link_libraries(talus_test_support PUBLIC talus_runtime)
target_compile_definitions(talus_test_support PUBLIC
  TALUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TALUS_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")

# Allocation counting (alloc_counter.hpp): replaces operator new (and interposes malloc) for the
# whole binary that links it, so only in test binaries of their own.
add_library(talus_alloc_counter OBJECT alloc_counter.cpp)
target_include_directories(talus_alloc_counter PUBLIC .)
