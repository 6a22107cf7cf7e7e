# talus-launch: manifest, trial session (pure: talus_launch_session), terminal keys, the process.
add_library(talus_launch_session STATIC session.cpp)
target_include_directories(talus_launch_session PUBLIC .)
target_link_libraries(talus_launch_session PUBLIC talus_runtime talus_enum_names)

add_executable(talus-launch main.cpp manifest.cpp keys.cpp)
target_link_libraries(talus-launch PRIVATE talus_launch_session talus_runtime talus_enum_names)
