# talus_backend: the bridge's hardware interface, its safety gate and the backends.
add_library(talus_backend STATIC
  src/output_gate.cpp
  src/sim_sea_backend.cpp
  src/sim_cable_backend.cpp
  src/udp_frames.cpp
  src/udp_backend.cpp
  src/replay_backend.cpp)
target_include_directories(talus_backend PUBLIC include)
# No DDS: contract types, the simulated worlds, recorded trials (replay) and the YAML/config core.
target_link_libraries(talus_backend PUBLIC talus_contracts talus_world talus_cable_plant talus_trialfile talus_core
                                    PRIVATE ZLIB::ZLIB)
