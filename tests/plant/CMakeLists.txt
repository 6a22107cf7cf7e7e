# Tests of talus_plant (hardware_bridge/sim): sensor models, SEA plant physics, sensor chain.
talus_add_gtest(talus_plant_tests
  SOURCES test_sensors.cpp test_sea_plant.cpp test_sea_drive.cpp test_sea_sensors.cpp
  LIBS talus_plant
  LABELS unit)
# Separate binary: it replaces the global operator new to count allocations.
talus_add_gtest(talus_plant_noalloc_tests
  SOURCES test_no_alloc.cpp
  LIBS talus_plant talus_alloc_counter
  LABELS unit)
# config/plant/sim-sea.yaml against the C++ presets (yaml-cpp only in the test).
talus_add_gtest(talus_plant_config_tests
  SOURCES test_sea_config.cpp
  LIBS talus_plant yaml-cpp
  LABELS unit)
