# controller.yaml -> ControllerConfig and the per-device law wrappers are a library without DDS:
# talus-sim (single runs, tables, --rig) runs the very law talus-controller runs.
add_library(talus_controller_core STATIC controller_config.cpp device_law.cpp device_controller.cpp law_requests.cpp
                                         stride_plan_file.cpp spring_guard.cpp
                                         sea_law_runner.cpp)
target_include_directories(talus_controller_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(talus_controller_core PUBLIC talus_core talus_contracts talus_laws talus_adaptive talus_cable_law
                                                   talus_plant)

add_executable(talus-controller main.cpp)
target_link_libraries(talus-controller PRIVATE talus_controller_core talus_runtime talus_heap_count)
