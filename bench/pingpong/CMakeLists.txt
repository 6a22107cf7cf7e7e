# talus-bench-pingpong: the transport floor beside the closed loop (./talus bench).
add_executable(talus-bench-pingpong pingpong.cpp)
target_link_libraries(talus-bench-pingpong PRIVATE talus_runtime)
