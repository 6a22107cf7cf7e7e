# talus-sim: closed-loop simulation (plant + law in one process, no DDS). The core is a static
# library so tests/sim can run the same code in-process.
add_library(talus_sim_core STATIC
  src/run.cpp
  src/tables.cpp
  src/config_yaml.cpp)
target_include_directories(talus_sim_core PUBLIC include)
target_link_libraries(talus_sim_core PUBLIC talus_laws talus_gait PRIVATE yaml-cpp Threads::Threads)
# Other areas' libraries are used when they exist in this tree.
if(TARGET talus_plant)
  target_link_libraries(talus_sim_core PRIVATE talus_plant)
  target_compile_definitions(talus_sim_core PUBLIC TALUS_SIM_HAVE_PLANT=1)
endif()
if(TARGET talus_adaptive)
  target_link_libraries(talus_sim_core PRIVATE talus_adaptive)
  target_compile_definitions(talus_sim_core PUBLIC TALUS_SIM_HAVE_ADAPTIVE=1)
endif()

# --rig links the bridge's and the controller's own libraries (their processes' code minus DDS);
# the core above stays free of them.
add_executable(talus-sim src/main.cpp src/rig.cpp)
target_link_libraries(talus-sim PRIVATE talus_sim_core CLI11::CLI11 nlohmann_json::nlohmann_json
                      talus_bridge_core talus_controller_core talus_trialfile)
