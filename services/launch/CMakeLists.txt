# talus-launch: manifest, trial session (pure: talus_launch_session), terminal keys, the process.
add_library(talus_launch_session STATIC session.cpp)
target_include_directories(talus_launch_session PUBLIC .)
target_link_libraries(talus_launch_session PUBLIC talus_runtime talus_enum_names)

# Deployment manifests (config/deploy/) and the systemd units written from them: no DDS.
add_library(talus_launch_deploy STATIC deploy_manifest.cpp deploy_systemd.cpp)
target_include_directories(talus_launch_deploy PUBLIC .)
target_link_libraries(talus_launch_deploy PUBLIC talus_core)

add_executable(talus-launch main.cpp manifest.cpp keys.cpp deploy_run.cpp)
target_link_libraries(talus-launch PRIVATE talus_launch_session talus_launch_deploy talus_runtime talus_enum_names
  talus_trialfile)

add_executable(talus-deploy deploy_main.cpp)
target_link_libraries(talus-deploy PRIVATE talus_launch_deploy talus_runtime)
