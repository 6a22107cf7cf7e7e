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

