# tests/dashboard: the pure parts of talus-dashboard (unit), and the real processes driven from
# outside (integration / browser): headless Chromium through playwright-core, the Foxglove
# WebSocket client, and a bad-input/load client (npm packages installed by npm ci from
# js/package-lock.json into the build tree, as tests/record does).
if(NOT TARGET talus_dashboard_core)
  return()
endif()

talus_add_gtest(talus_dashboard_core_test
  SOURCES core_test.cpp
  LIBS talus_dashboard_core
  LABELS unit)

# Node packages for the outside drivers, installed at build time into the build tree (npm ci from
# the committed lock, only when it changed), with the scripts beside them.
set(TALUS_DASHBOARD_JS ${CMAKE_CURRENT_BINARY_DIR}/js)
file(GLOB _dash_js CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/js/*.mjs)
add_custom_command(
  OUTPUT ${TALUS_DASHBOARD_JS}/node_modules/.talus-lock
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/js/install.sh ${CMAKE_CURRENT_SOURCE_DIR}/js ${TALUS_DASHBOARD_JS}
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/js/package.json ${CMAKE_CURRENT_SOURCE_DIR}/js/package-lock.json ${_dash_js}
          ${CMAKE_CURRENT_SOURCE_DIR}/js/install.sh
  COMMENT "dashboard test drivers: npm ci (playwright-core, @foxglove/ws-protocol, ws)"
  VERBATIM)
add_custom_target(talus_dashboard_test_js ALL DEPENDS ${TALUS_DASHBOARD_JS}/node_modules/.talus-lock)

add_executable(talus_dashboard_system_test dashboard_system_test.cpp)
target_link_libraries(talus_dashboard_system_test PRIVATE talus_test_support talus_safety GTest::gtest GTest::gtest_main)
target_compile_definitions(talus_dashboard_system_test PRIVATE
  TALUS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  TALUS_BIN_DIR="${CMAKE_RUNTIME_OUTPUT_DIRECTORY}"
  TALUS_DASHBOARD_JS="${TALUS_DASHBOARD_JS}"
  TALUS_DASHBOARD_ARTIFACTS="${CMAKE_CURRENT_BINARY_DIR}/artifacts")
add_dependencies(talus_dashboard_system_test talus_dashboard_test_js talus-dashboard talus-dashboard-user
  talus-supervisor talus-bridge talus-controller talus-sim)
# Screenshots, logs and exported files stay in build/<preset>/tests/dashboard/artifacts/<test>/.
# RUN_SERIAL: a headless browser beside other real-time tests misses its waits on 2 cores. One
# label (a list would shift the property pairs: see cmake/TalusTesting.cmake).
gtest_discover_tests(talus_dashboard_system_test DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS browser TIMEOUT 600 RUN_SERIAL TRUE)
