# Adaptive backstepping law tests (thesis ch. 4 / 6.1 / App. C). The thesis plant, reference and
# disturbance used here live in thesis_harness.hpp.
talus_add_gtest(talus_adaptive_tests
  SOURCES test_observer_design.cpp test_observer.cpp test_law.cpp test_closed_loop.cpp test_robust.cpp test_phase_model.cpp
  LIBS talus_adaptive
  LABELS unit)
talus_add_gtest(talus_adaptive_noalloc_tests
  SOURCES test_no_alloc.cpp
  LIBS talus_adaptive talus_alloc_counter
  LABELS unit)

# The adaptation study behind docs/controllers-adaptive.md (not a test):
#   talus_adaptive_study [csv_dir] [all|extra]
add_executable(talus_adaptive_study adaptive_study.cpp)
target_link_libraries(talus_adaptive_study PRIVATE talus_adaptive)

# Cross-check on the project's plant library when it is part of the build.
if(TARGET talus_plant)
  talus_add_gtest(talus_adaptive_plant_tests
    SOURCES test_on_talus_plant.cpp
    LIBS talus_adaptive talus_plant
    LABELS unit)
endif()
