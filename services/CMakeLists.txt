# services/: the runtime every Talus process links.
#   talus_core     - YAML configuration, system configuration (config/talus.yaml), clocks,
#                    periodic loop, histograms (no DDS: the contract types of talus_contracts)
#   talus_runtime  - contracts' type support, topic names, typed DDS endpoints from the XML
#                    profiles, process bootstrap (flags, logging, signals), contracts as on the
#                    wire (talus/wire.hpp)
add_library(talus_core STATIC
  src/config.cpp
  src/system_config.cpp
  src/histogram.cpp
  src/loop.cpp
  src/realtime.cpp
  src/origin.cpp
  src/limits.cpp
  src/run_stats.cpp
  src/participant_id.cpp)
target_include_directories(talus_core PUBLIC include)
target_link_libraries(talus_core PUBLIC talus_contracts yaml-cpp spdlog::spdlog nlohmann_json::nlohmann_json Threads::Threads)
target_compile_definitions(talus_core PRIVATE TALUS_DEFAULT_CONFIG_DIR="${TALUS_DEFAULT_CONFIG_DIR}")

add_library(talus_runtime STATIC
  src/process.cpp
  src/child_process.cpp
  src/heartbeat.cpp
  src/loop_counts.cpp
  src/topics.cpp
  src/security_policy.cpp
  src/dds_security.cpp
  src/wire.cpp
  src/bus.cpp)
target_include_directories(talus_runtime PUBLIC include)
target_link_libraries(talus_runtime PUBLIC talus_core talus_msgs fastrtps CLI11::CLI11)

# Counting operator new per thread (talus/heap_count.hpp): an object library, because it
# replaces the global allocator of the program that links it (talus-bridge, talus-controller).
add_library(talus_heap_count OBJECT src/heap_count.cpp)
target_include_directories(talus_heap_count PUBLIC include)

# Programs built on the runtime.
add_subdirectory(launch)
add_subdirectory(security)
