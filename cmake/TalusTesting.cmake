# talus_add_gtest(<name> SOURCES <files...> LIBS <targets...> [LABELS <labels...>] [RUN_SERIAL]
#                 [SERIAL_FILTER <gtest filter>] [LOCK <resource>])
# One GoogleTest executable, its tests discovered into ctest. RUN_SERIAL: ctest runs each of
# its tests with nothing beside it (a test that loads the CPU on purpose, or one that judges
# 1 kHz tracking over DDS); SERIAL_FILTER: only the tests matching the filter. LOCK: no two
# tests holding the same resource run at once, while lighter tests still run beside them
# (talus_full_rig: a whole launched system, five or more 1 kHz processes; two of those on 2 cores
# starve each other's loops past the 100 ms command limit).
function(talus_add_gtest name)
  cmake_parse_arguments(T "RUN_SERIAL" "SERIAL_FILTER;LOCK" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    TALUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    TALUS_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}")
  # One label: gtest_discover_tests(PROPERTIES) takes name/value pairs and splits a list value
  # into separate arguments, so "integration;netns" shifted every pair after it (the netns and
  # dashboard tests silently lost RUN_SERIAL that way).
  list(LENGTH T_LABELS n_labels)
  if(n_labels GREATER 1)
    message(FATAL_ERROR "talus_add_gtest(${name}): one label, not '${T_LABELS}'")
  endif()
  if(T_RUN_SERIAL)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}" RUN_SERIAL TRUE)
  elseif(T_LOCK)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}" RESOURCE_LOCK "${T_LOCK}")
  elseif(T_SERIAL_FILTER)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "${T_SERIAL_FILTER}"
                         PROPERTIES LABELS "${T_LABELS}" RUN_SERIAL TRUE)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 TEST_FILTER "-${T_SERIAL_FILTER}"
                         PROPERTIES LABELS "${T_LABELS}")
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${T_LABELS}")
  endif()
endfunction()
