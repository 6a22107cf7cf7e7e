# Cable-driven orthosis: plant (talus_cable_plant), law (talus_cable_law), closed loop.
talus_add_gtest(test_cable_plant
  SOURCES test_cable_plant.cpp
  LIBS talus_cable_plant talus_alloc_counter
  LABELS unit)
talus_add_gtest(test_cable_law
  SOURCES test_cable_law.cpp
  LIBS talus_cable_law talus_alloc_counter
  LABELS unit)
talus_add_gtest(test_cable_closed_loop
  SOURCES test_cable_closed_loop.cpp
  LIBS talus_cable_plant talus_cable_law talus_alloc_counter
  LABELS unit)
# The YAML parameter files against the structs (yaml-cpp only in the test).
talus_add_gtest(test_cable_config
  SOURCES test_cable_config.cpp
  LIBS talus_cable_plant talus_cable_law yaml-cpp
  LABELS unit)
