# The contracts: fastddsgen runs at build time, output stays in the build tree.
include(TalusIdl)
talus_idl_library(talus_msgs
  Common.idl
  SensorSample.idl
  ActuatorCommand.idl
  ControllerState.idl
  SafetyStatus.idl
  OperatorRequest.idl
  Heartbeat.idl)

# Name tables of every contract enum (talus/enum_names.hpp), generated from the same files.
include(TalusEnumNames)
talus_enum_names(talus_enum_names
  Common.idl
  SensorSample.idl
  ControllerState.idl
  SafetyStatus.idl
  OperatorRequest.idl)
