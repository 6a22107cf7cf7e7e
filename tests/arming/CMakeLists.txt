# Arming at any moment: the shipped laws started from the measured state at random instants of
# the simulated gait, offline (the rig's composition: bridge backend + OutputGate + DeviceLaw).
talus_add_gtest(talus_arming_test
  SOURCES arming_test.cpp
  LIBS talus_bridge_core talus_controller_core talus_supervisor_app
  LABELS acceptance)
