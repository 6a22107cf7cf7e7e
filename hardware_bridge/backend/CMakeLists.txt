# talus_backend: the bridge's hardware interface, its safety gate and the backends.
add_library(talus_backend STATIC
  src/output_gate.cpp
  src/sim_sea_backend.cpp
  src/sim_cable_backend.cpp
  src/udp_frames.cpp
  src/udp_backend.cpp
  src/replay_backend.cpp)
target_include_directories(talus_backend PUBLIC include)
target_link_libraries(talus_backend PUBLIC talus_msgs talus_world talus_cable_plant talus_core)
# The replay backend reads MCAP with talus_trialfile.
target_link_libraries(talus_backend PRIVATE talus_trialfile talus_runtime)
