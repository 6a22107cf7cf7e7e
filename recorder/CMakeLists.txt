# recorder/: trial recording to MCAP, replay and export over DDS. The file formats (MCAP,
# IDL/CDR, CSV tables, contract schemas) are trialfile/'s talus_trialfile.
#   talus_record_dds      raw DDS type support: records/replays payload bytes exactly as on the wire
#   talus-record, talus-replay, talus-export, talus-mcap (info | check | recover | cat)
add_library(talus_record_dds STATIC dds/src/raw_type.cpp dds/src/recorder.cpp dds/src/trial_config.cpp)
target_include_directories(talus_record_dds PUBLIC dds/include)
target_link_libraries(talus_record_dds PUBLIC talus_trialfile talus_runtime PRIVATE talus_launch_session talus_enum_names)

add_executable(talus-record app/record_main.cpp)
target_link_libraries(talus-record PRIVATE talus_record_dds)
add_executable(talus-replay app/replay_main.cpp)
target_link_libraries(talus-replay PRIVATE talus_record_dds)
add_executable(talus-export app/export_main.cpp app/exporter.cpp)
target_link_libraries(talus-export PRIVATE talus_trialfile CLI11::CLI11)
add_executable(talus-mcap app/mcap_main.cpp)
target_link_libraries(talus-mcap PRIVATE talus_trialfile CLI11::CLI11)

if(EXISTS ${PROJECT_SOURCE_DIR}/bench/record/CMakeLists.txt AND NOT TARGET talus-record-bench)
  add_subdirectory(${PROJECT_SOURCE_DIR}/bench/record ${CMAKE_BINARY_DIR}/bench/record)
endif()
