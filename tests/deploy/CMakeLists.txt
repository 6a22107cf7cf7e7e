# Deployment across lab machines (issue 16): manifests, talus-launch --host / --status, systemd
# units, and the multi-host fault tests in network namespaces.
talus_add_gtest(talus_deploy_manifest_test
  SOURCES deploy_manifest_test.cpp ${PROJECT_SOURCE_DIR}/services/launch/manifest.cpp
  LIBS talus_launch_deploy
  LABELS unit)

# talus-launch --host / --status, restart into a disarmed rig, a second bridge refused, a
# bilateral trip (real processes on this host).
talus_add_gtest(talus_deploy_process_test
  SOURCES deploy_process_test.cpp
  LIBS talus_test_support talus_runtime
  LABELS integration
  LOCK talus_full_rig)
add_dependencies(talus_deploy_process_test talus-launch talus-bridge talus-controller talus-supervisor talus-arm
  talus-reset)

# Three hosts in network namespaces (root only; skips elsewhere): link cuts, loss, discovery
# servers. RUN_SERIAL: each test runs a whole rig.
talus_add_gtest(talus_netns_test
  SOURCES netns_test.cpp
  LIBS talus_test_support talus_runtime
  LABELS netns
  RUN_SERIAL)
add_dependencies(talus_netns_test talus-launch talus-bridge talus-controller talus-supervisor talus-record talus-arm
  talus-reset)

# talus-deploy --systemd: unit contents; systemd-analyze verify where installed.
talus_add_gtest(talus_deploy_systemd_test
  SOURCES systemd_test.cpp
  LIBS talus_test_support
  LABELS unit)
add_dependencies(talus_deploy_systemd_test talus-deploy)
