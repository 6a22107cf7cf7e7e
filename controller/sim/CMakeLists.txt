# talus-sim: closed-loop simulation (plant + law in one process, no DDS). The core is a static
# library so tests/sim can run the same code in-process. It composes what the rig runs: the
# simulated orthosis of talus_world (through the sim-sea backend's sample filling) and
# talus-controller's law (talus_controller_core).
add_library(talus_sim_core STATIC
  src/dense_qp.cpp
  src/run.cpp
  src/run_config.cpp
  src/tables.cpp
  src/tracking_floor.cpp)
target_include_directories(talus_sim_core PUBLIC include)
target_link_libraries(talus_sim_core PUBLIC talus_controller_core talus_world talus_backend Eigen3::Eigen
                      PRIVATE Threads::Threads)

# --rig links the bridge's own library too (its process's code minus the DDS entities).
add_executable(talus-sim src/main.cpp src/rig.cpp)
target_link_libraries(talus-sim PRIVATE talus_sim_core CLI11::CLI11 nlohmann_json::nlohmann_json
                      talus_bridge_core talus_trialfile talus_runtime
                      talus_supervisor_app  # safety.yaml and the supervisor's checks
                      talus_launch_session)  # the device's tracking terms, as talus-launch reports them
