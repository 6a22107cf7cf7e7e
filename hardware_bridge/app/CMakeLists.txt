# bridge.yaml -> BridgeConfig and the steps of a tick are a library: talus-sim --rig builds the
# same backend from the same file and ticks it the same way.
add_library(talus_bridge_core STATIC bridge_config.cpp bridge_tick.cpp)
target_include_directories(talus_bridge_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(talus_bridge_core PUBLIC talus_backend talus_runtime)

add_executable(talus-bridge main.cpp)
target_link_libraries(talus-bridge PRIVATE talus_bridge_core talus_heap_count)
