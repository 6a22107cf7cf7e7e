# talus_plant: physically faithful simulation of the Kirtas 2018 series-elastic orthosis
# (thesis eq. 4.1-4.2 + motor/drive/screw/friction/end-stop layers) and generic sensor
# models. Pure C++, no DDS.
add_library(talus_plant STATIC
  src/sensors.cpp
  src/sea_params.cpp
  src/sea_plant.cpp
  src/sea_sensors.cpp)
target_include_directories(talus_plant PUBLIC include)
target_link_libraries(talus_plant PUBLIC talus_gait)  # the wearer layer: ankle impedance parameters
target_compile_features(talus_plant PUBLIC cxx_std_17)
