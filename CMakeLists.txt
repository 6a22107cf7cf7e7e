cmake_minimum_required(VERSION 3.22)
project(talus VERSION 0.1.0 LANGUAGES CXX)

# Talus: DDS-based distributed real-time control for active ankle-foot orthoses.
# Layout: trialfile/ (recorded trials as files, no DDS), idl/ (contracts)
#         -> services/ (runtime library every process uses)
#         -> hardware_bridge/, controller/, supervisor/ (processes and their libraries).

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(TALUS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TALUS_BUILD_TESTS "Build the test suite" ON)
# Developer aid: leave out parts (folder names such as "sim;laws") while they are being written.
set(TALUS_EXCLUDE_PARTS "" CACHE STRING "parts to leave out of the build")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

add_compile_options(-Wall -Wextra -Wpedantic)
if(TALUS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)

find_package(fastcdr REQUIRED)
find_package(fastrtps 2.9 REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(spdlog REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(ZLIB REQUIRED)

# Where processes look for config/ when neither --config nor TALUS_CONFIG_DIR says otherwise.
set(TALUS_DEFAULT_CONFIG_DIR "${CMAKE_CURRENT_SOURCE_DIR}/config")

# Every built program lands in one place so `./talus <tool>` finds `talus-<tool>`.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

if(TALUS_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  include(TalusTesting)
endif()

add_subdirectory(trialfile)
add_subdirectory(idl)
add_subdirectory(services)
add_subdirectory(hardware_bridge)
add_subdirectory(controller)
add_subdirectory(supervisor)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/recorder/CMakeLists.txt AND NOT recorder IN_LIST TALUS_EXCLUDE_PARTS)
  add_subdirectory(recorder)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/dashboard/CMakeLists.txt AND TARGET talus_record_dds AND NOT dashboard IN_LIST TALUS_EXCLUDE_PARTS)
  add_subdirectory(dashboard)
endif()
if(TALUS_BUILD_TESTS)
  add_subdirectory(tests)
endif()
add_subdirectory(bench)

# The libraries below the processes are pure C++: no DDS (docs/ARCHITECTURE.md, "Libraries").
include(TalusDdsFree)
talus_check_dds_free(talus_core talus_contracts talus_trialfile talus_gait talus_plant talus_world
                     talus_cable_plant talus_backend talus_laws talus_adaptive talus_cable_law
                     talus_controller_core talus_sim_core talus_safety)
