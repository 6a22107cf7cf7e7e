# The contracts, from the IDL files at build time (output stays in the build tree):
#   talus_contracts  the types as plain C++ without DDS (talus/contracts.hpp; talus-idl-cpp)
#   talus_msgs       their DDS type support (fastddsgen PubSubTypes + TypeObjects, fastcdr)
include(TalusIdl)
talus_idl_library(talus_msgs talus_contracts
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
