# trialfile/: recorded trials as files, without DDS. Used by the recorder (recorder/), the
# bridge's replay backend, talus-sim --rig and the tests.
#   talus_trialfile   MCAP writer, reader, validation, recovery of truncated files; OMG IDL subset
#                     parser, CDR decoder, table flattening and its inverse (CSV columns); the Talus
#                     contracts as omgidl schemas (IDL text with Common.idl inlined, generated from
#                     idl/); one topic of a recording (MCAP or CSV) as contract types, by their
#                     field walk (talus/trialfile/recording_source.hpp)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)

set(TALUS_MCAP_SOURCES
  ${CMAKE_CURRENT_SOURCE_DIR}/src/crc32.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/format.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/compression.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/sink.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/writer.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/reader.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/idl.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/cdr.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/table.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/table_reader.cpp)
set(TALUS_MCAP_SOURCES ${TALUS_MCAP_SOURCES} CACHE INTERNAL "talus_trialfile's format sources (for the fuzz target)")

# --- omgidl schemas of the contracts, generated from idl/ at configure time -------------
# Schema data must be one self-contained IDL text (MCAP registry, "omgidl"): each file's
# #include "X.idl" is replaced by X's content.
set(_idl_dir ${PROJECT_SOURCE_DIR}/idl)
file(GLOB _idl_files ${_idl_dir}/*.idl)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_idl_files})
set(_schema_entries "")
foreach(_idl ${_idl_files})
  get_filename_component(_stem ${_idl} NAME_WE)
  file(READ ${_idl} _text)
  string(REGEX MATCHALL "#include \"[A-Za-z0-9_]+\\.idl\"" _incs "${_text}")
  foreach(_inc ${_incs})
    string(REGEX REPLACE "#include \"([A-Za-z0-9_]+\\.idl)\"" "\\1" _inc_file "${_inc}")
    file(READ ${_idl_dir}/${_inc_file} _inc_text)
    string(REPLACE "${_inc}" "${_inc_text}" _text "${_text}")
  endforeach()
  if(_text MATCHES "(^|\n)[ \t]*#")
    message(FATAL_ERROR "${_idl}: preprocessor directive left after inlining includes; omgidl schemas must be self-contained")
  endif()
  if(_text MATCHES "\\)talus_idl\"")
    message(FATAL_ERROR "${_idl} contains the raw-string delimiter )talus_idl\"")
  endif()
  string(APPEND _schema_entries "    {\"${_stem}.idl\", R\"talus_idl(${_text})talus_idl\"},\n")
endforeach()
file(READ src/idl_texts.cpp.in _template)
string(REPLACE "@_schema_entries@" "${_schema_entries}" _generated "${_template}")
file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/generated/idl_texts.cpp CONTENT "${_generated}")

execute_process(COMMAND git -C ${PROJECT_SOURCE_DIR} describe --always --dirty --abbrev=12
                OUTPUT_VARIABLE TALUS_GIT_DESCRIBE OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT TALUS_GIT_DESCRIBE)
  set(TALUS_GIT_DESCRIBE "unknown")
endif()

add_library(talus_trialfile STATIC
  ${TALUS_MCAP_SOURCES}
  src/contracts.cpp
  src/recording_source.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/generated/idl_texts.cpp)
target_include_directories(talus_trialfile PUBLIC include)
target_link_libraries(talus_trialfile PUBLIC nlohmann_json::nlohmann_json Threads::Threads
                                      PRIVATE PkgConfig::ZSTD PkgConfig::LZ4 ZLIB::ZLIB)
set_source_files_properties(src/contracts.cpp PROPERTIES COMPILE_DEFINITIONS
  "TALUS_VERSION=\"${PROJECT_VERSION}\";TALUS_GIT_DESCRIBE=\"${TALUS_GIT_DESCRIBE}\"")

# libFuzzer target for the reader, the IDL parser and the CDR decoder (needs clang; optional).
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/TalusMcapFuzz.cmake)

# Build tool: the contract types of idl/ as plain C++ (run by idl/CMakeLists.txt).
add_executable(talus-idl-cpp tools/idl_cpp.cpp)
target_link_libraries(talus-idl-cpp PRIVATE talus_trialfile)
set_target_properties(talus-idl-cpp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
