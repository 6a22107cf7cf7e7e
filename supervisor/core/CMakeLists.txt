# talus_safety: the supervisor's limits, condition checks and state machine. Pure C++ on
# explicit state, no DDS (the contract types of talus_contracts).
add_library(talus_safety STATIC
  src/ankle.cpp
  src/names.cpp
  src/params.cpp
  src/thermal.cpp
  src/trip_list.cpp
  src/checks.cpp
  src/monitor.cpp
  src/state_machine.cpp
  src/supervisor.cpp
  src/device_watch.cpp
  src/requests.cpp
  src/status_pacer.cpp)
target_include_directories(talus_safety PUBLIC include)
target_link_libraries(talus_safety PUBLIC talus_contracts PRIVATE talus_enum_names)
