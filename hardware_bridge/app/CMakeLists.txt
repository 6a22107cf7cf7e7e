# bridge.yaml -> BridgeConfig is a library: talus-sim --rig builds the same backend from it.
add_library(talus_bridge_config STATIC bridge_config.cpp)
target_include_directories(talus_bridge_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(talus_bridge_config PUBLIC talus_backend talus_runtime)

add_executable(talus-bridge main.cpp)
target_link_libraries(talus-bridge PRIVATE talus_bridge_config)
