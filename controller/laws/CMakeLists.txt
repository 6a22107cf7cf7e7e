# talus_laws: the series-elastic law interface, the two-loop PID baseline (thesis Sec. 4.4,
# Appendix C), gait-synchronised reference generation (Sec. 3.2, 6.2) and the force -> motor
# current conversion (eq. 3.1). Pure C++, allocation-free step functions, no DDS.
add_library(talus_laws
  src/two_loop_pid.cpp
  src/force_to_current.cpp
  src/gait_reference.cpp
  src/step_reference.cpp
  src/reference_shaper.cpp
  src/stride_plan.cpp)
target_include_directories(talus_laws PUBLIC include)
target_link_libraries(talus_laws PUBLIC talus_gait)
target_compile_features(talus_laws PUBLIC cxx_std_17)
