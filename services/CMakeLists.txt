# services/: the runtime every Talus process links.
#   talus_core     - YAML configuration, clocks, periodic loop, histograms (no DDS)
#   talus_runtime  - contracts, topic names, typed DDS endpoints from the XML profiles,
#                    system configuration, process bootstrap (flags, logging, signals),
#                    contracts as on the wire (talus/wire.hpp)
add_library(talus_core STATIC
  src/config.cpp
  src/histogram.cpp
  src/loop.cpp)
target_include_directories(talus_core PUBLIC include)
target_link_libraries(talus_core PUBLIC yaml-cpp spdlog::spdlog Threads::Threads)

add_library(talus_runtime STATIC
  src/system_config.cpp
  src/process.cpp
  src/child_process.cpp
  src/heartbeat.cpp
  src/topics.cpp
  src/wire.cpp
  src/bus.cpp)
target_include_directories(talus_runtime PUBLIC include)
target_link_libraries(talus_runtime PUBLIC talus_core talus_msgs fastrtps CLI11::CLI11)
target_compile_definitions(talus_runtime PRIVATE TALUS_DEFAULT_CONFIG_DIR="${TALUS_DEFAULT_CONFIG_DIR}")

# Programs built on the runtime.
add_subdirectory(launch)
