# Acceptance tests of talus-sim (thesis Table 7.1 reproduction, realistic plant stability, CLI,
# run files read as controller.yaml is).
talus_add_gtest(test_sim
  SOURCES test_run.cpp test_cli.cpp test_table71_pid.cpp test_table71.cpp test_gait_sync.cpp test_realistic.cpp
          test_realistic_1khz.cpp test_wearer.cpp test_table73.cpp test_tracking_floor.cpp
          test_stride_plan_file.cpp
  LIBS talus_sim_core talus_adaptive talus_test_support nlohmann_json::nlohmann_json
  LABELS acceptance)
add_dependencies(test_sim talus-sim)
