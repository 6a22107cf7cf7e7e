# talus_add_gtest(<name> SOURCES <files...> LIBS <targets...> [LABELS <labels...>] [RUN_SERIAL])
# One GoogleTest executable, its tests discovered into ctest. RUN_SERIAL: ctest runs each of
# its tests with nothing beside it (a test that loads the CPU on purpose).
function(talus_add_gtest name)
  cmake_parse_arguments(T "RUN_SERIAL" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    TALUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TALUS_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  if(T_RUN_SERIAL)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}" RUN_SERIAL TRUE)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
  endif()
endfunction()
