# libFuzzer target for the MCAP reader, the IDL parser and the CDR decoder: any byte string
# must give a clean error or a result, never a crash, hang or leak.
# libFuzzer needs clang (Debian package `clang`); without it the target is left out.
find_program(TALUS_CLANGXX NAMES clang++ clang++-16 clang++-15 clang++-14)
if(NOT TALUS_CLANGXX)
  message(STATUS "talus: clang++ not found, talus_mcap_fuzz (libFuzzer) is not built")
  return()
endif()
set(TALUS_MCAP_FUZZER ${CMAKE_BINARY_DIR}/bin/talus_mcap_fuzz CACHE INTERNAL "")
set(_json_inc "")
if(TARGET nlohmann_json::nlohmann_json)
  get_target_property(_json_inc nlohmann_json::nlohmann_json INTERFACE_INCLUDE_DIRECTORIES)
endif()
set(_inc_flags -I${CMAKE_CURRENT_LIST_DIR}/../include)
foreach(_d ${_json_inc})
  list(APPEND _inc_flags -I${_d})
endforeach()
add_custom_command(
  OUTPUT ${TALUS_MCAP_FUZZER}
  COMMAND ${TALUS_CLANGXX} -std=c++17 -O1 -g -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined
          ${_inc_flags} ${CMAKE_CURRENT_LIST_DIR}/mcap_fuzz.cpp ${TALUS_MCAP_SOURCES}
          -lzstd -llz4 -lz -lpthread -o ${TALUS_MCAP_FUZZER}
  DEPENDS ${CMAKE_CURRENT_LIST_DIR}/mcap_fuzz.cpp ${TALUS_MCAP_SOURCES}
  COMMENT "clang++ libFuzzer: talus_mcap_fuzz"
  VERBATIM)
add_custom_target(talus_mcap_fuzz ALL DEPENDS ${TALUS_MCAP_FUZZER})
