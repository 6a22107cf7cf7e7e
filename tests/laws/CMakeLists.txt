talus_add_gtest(test_laws
  SOURCES test_two_loop_pid.cpp test_force_to_current.cpp test_gait_reference.cpp test_step_reference.cpp
          test_reference_shaper.cpp test_stride_plan.cpp
  LIBS talus_laws talus_gait
  LABELS unit)
