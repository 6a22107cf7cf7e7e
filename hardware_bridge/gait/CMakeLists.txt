# talus_gait: healthy-gait reference (Kirtas 2018 Appendix C Fourier fits), ground-reaction
# disturbance, gait clock with stride schedules, schematic foot-load signals. Pure C++, no DDS.
add_library(talus_gait
  src/ankle_reference.cpp
  src/disturbance.cpp
  src/gait_clock.cpp
  src/foot_load.cpp
  src/ankle_impedance.cpp)
target_include_directories(talus_gait PUBLIC include)
target_compile_features(talus_gait PUBLIC cxx_std_17)
