# tests/record: talus_trialfile (format, CRCs, recovery, IDL/CDR decoding), the recorder, replay and
# export as real processes over real DDS, the independent node readers, and a bounded fuzz run.
add_library(talus_record_test_support STATIC expected_json_lib.cpp mcap_test_files.cpp)
target_include_directories(talus_record_test_support PUBLIC .)
target_link_libraries(talus_record_test_support PUBLIC talus_test_support talus_trialfile nlohmann_json::nlohmann_json)

add_executable(talus-record-expected expected_main.cpp)
target_link_libraries(talus-record-expected PRIVATE talus_record_test_support CLI11::CLI11)
add_executable(talus-mcap-seeds fuzz_seeds.cpp)
target_link_libraries(talus-mcap-seeds PRIVATE talus_record_test_support)

talus_add_gtest(talus_mcap_test
  SOURCES mcap_format_test.cpp mcap_decode_test.cpp contract_types_test.cpp
  LIBS talus_record_test_support
  LABELS unit)

talus_add_gtest(talus_reorder_test SOURCES reorder_test.cpp LIBS talus_record_dds LABELS unit)
# talus-replay's writer profiles against the classes' writer profiles (one participant, no traffic).
talus_add_gtest(talus_replay_profile_test SOURCES replay_profile_test.cpp LIBS talus_test_support LABELS unit)

talus_add_gtest(talus_record_test
  SOURCES record_process_test.cpp
  LIBS talus_record_test_support
  LABELS integration)
add_dependencies(talus_record_test talus-record talus-replay talus-export talus-mcap talus-contract-probe)

# Independent readers (npm: @mcap/core, @foxglove/omgidl-*); installs them with npm ci when missing.
add_test(NAME record.independent_readers
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/js/run_check.sh ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
                 ${CMAKE_CURRENT_BINARY_DIR}/js)
set_tests_properties(record.independent_readers PROPERTIES LABELS integration TIMEOUT 300
                     ENVIRONMENT "TALUS_CONFIG_DIR=${PROJECT_SOURCE_DIR}/config;TALUS_REALTIME=off")
add_custom_target(talus_record_js_deps DEPENDS talus-record talus-mcap talus-record-expected talus-contract-probe talus-sim)

# libFuzzer on the reader, IDL parser and CDR decoder: a short bounded run (needs clang).
if(TARGET talus_mcap_fuzz)
  add_test(NAME record.fuzz_reader
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/run_fuzz.sh ${TALUS_MCAP_FUZZER}
                   ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}/talus-mcap-seeds ${CMAKE_CURRENT_BINARY_DIR}/fuzz 25)
  set_tests_properties(record.fuzz_reader PROPERTIES LABELS fuzz TIMEOUT 180)
endif()
