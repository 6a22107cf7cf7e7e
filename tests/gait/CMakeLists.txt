talus_add_gtest(test_gait
  SOURCES test_ankle_reference.cpp test_disturbance.cpp test_gait_clock.cpp test_foot_load.cpp test_ankle_impedance.cpp
  LIBS talus_gait
  LABELS unit)
