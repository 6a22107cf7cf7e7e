#pragma once
// Umbrella for the generated contract types (idl/) and their type supports.
#include <ActuatorCommandPubSubTypes.h>
#include <ControllerStatePubSubTypes.h>
#include <HeartbeatPubSubTypes.h>
#include <OperatorRequestPubSubTypes.h>
#include <SafetyStatusPubSubTypes.h>
#include <SensorSamplePubSubTypes.h>

namespace talus {

// TypeSupportOf<T>::type is the fastddsgen PubSubType of contract T.
template <typename T>
struct TypeSupportOf;

#define TALUS_TYPE_SUPPORT(T)        \
  template <>                        \
  struct TypeSupportOf<msg::T> {     \
    using type = msg::T##PubSubType; \
  };
TALUS_TYPE_SUPPORT(SensorSample)
TALUS_TYPE_SUPPORT(ActuatorCommand)
TALUS_TYPE_SUPPORT(ControllerState)
TALUS_TYPE_SUPPORT(SafetyStatus)
TALUS_TYPE_SUPPORT(SafetyEvent)
TALUS_TYPE_SUPPORT(OperatorRequest)
TALUS_TYPE_SUPPORT(OperatorResponse)
TALUS_TYPE_SUPPORT(Heartbeat)
#undef TALUS_TYPE_SUPPORT

}  // namespace talus
