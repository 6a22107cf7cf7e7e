# dashboard/: the operator's live web page (talus-dashboard) and its operator tool.
#   talus_dashboard_core  (no DDS, no sockets) min/max decimation, frame queues, login (Argon2id
#                         hashes, rate limit, sessions), request validation, process health, the
#                         live model and review of recorded trials
#   talus-dashboard       DDS reader/writer + HTTP/WebSocket server (Boost.Beast) + Foxglove
#                         WebSocket protocol; serves the page built by talus_dashboard_web
#   talus-dashboard-user  add | remove | list operators in the users file
#   talus_dashboard_web   npm ci + esbuild: dashboard/web (TypeScript, uPlot) -> build tree
find_package(PkgConfig REQUIRED)
pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
find_package(Boost 1.74 REQUIRED)
find_package(OpenSSL REQUIRED)

add_library(talus_dashboard_core STATIC
  core/src/minmax_decimator.cpp
  core/src/frame_queue.cpp
  core/src/auth.cpp
  core/src/request.cpp
  core/src/health.cpp
  core/src/live_model.cpp
  core/src/trial.cpp
  core/src/dashboard_config.cpp)
target_include_directories(talus_dashboard_core PUBLIC core/include)
target_link_libraries(talus_dashboard_core PUBLIC talus_core talus_runtime talus_safety talus_trialfile
                                           nlohmann_json::nlohmann_json PRIVATE PkgConfig::SODIUM)

# --- the page: TypeScript -> one JS bundle + CSS + index.html, in the build tree ------------
set(TALUS_DASHBOARD_WWW ${CMAKE_CURRENT_BINARY_DIR}/www)
file(GLOB _web_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/web/src/*)
add_custom_command(
  OUTPUT ${TALUS_DASHBOARD_WWW}/index.html ${TALUS_DASHBOARD_WWW}/app.js
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/web/build.sh ${CMAKE_CURRENT_SOURCE_DIR}/web
          ${CMAKE_CURRENT_BINARY_DIR}/web ${TALUS_DASHBOARD_WWW}
  DEPENDS ${_web_sources} ${CMAKE_CURRENT_SOURCE_DIR}/web/package.json ${CMAKE_CURRENT_SOURCE_DIR}/web/package-lock.json
          ${CMAKE_CURRENT_SOURCE_DIR}/web/build.mjs ${CMAKE_CURRENT_SOURCE_DIR}/web/build.sh
  COMMENT "dashboard page: npm ci + esbuild"
  VERBATIM)
add_custom_target(talus_dashboard_web ALL DEPENDS ${TALUS_DASHBOARD_WWW}/index.html)

add_executable(talus-dashboard app/main.cpp app/server.cpp)
target_include_directories(talus-dashboard PRIVATE app)
target_link_libraries(talus-dashboard PRIVATE talus_dashboard_core talus_record_dds talus_runtime
                                      Boost::headers OpenSSL::SSL OpenSSL::Crypto Threads::Threads)
target_compile_definitions(talus-dashboard PRIVATE TALUS_DASHBOARD_WWW="${TALUS_DASHBOARD_WWW}")
add_dependencies(talus-dashboard talus_dashboard_web)

add_executable(talus-dashboard-user app/user_main.cpp)
target_link_libraries(talus-dashboard-user PRIVATE talus_dashboard_core talus_runtime)
