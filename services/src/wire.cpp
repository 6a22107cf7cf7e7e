#include "talus/wire.hpp"

#include <fastdds/dds/topic/TopicDataType.hpp>

#include <cstring>
#include <map>
#include <memory>

namespace talus::wire {

namespace {

std::unique_ptr<eprosima::fastdds::dds::TopicDataType> type_support(const std::string& name) {
  if (name == "talus::msg::SensorSample") return std::make_unique<msg::SensorSamplePubSubType>();
  if (name == "talus::msg::ActuatorCommand") return std::make_unique<msg::ActuatorCommandPubSubType>();
  if (name == "talus::msg::ControllerState") return std::make_unique<msg::ControllerStatePubSubType>();
  if (name == "talus::msg::SafetyStatus") return std::make_unique<msg::SafetyStatusPubSubType>();
  if (name == "talus::msg::SafetyEvent") return std::make_unique<msg::SafetyEventPubSubType>();
  if (name == "talus::msg::OperatorRequest") return std::make_unique<msg::OperatorRequestPubSubType>();
  if (name == "talus::msg::OperatorResponse") return std::make_unique<msg::OperatorResponsePubSubType>();
  if (name == "talus::msg::Heartbeat") return std::make_unique<msg::HeartbeatPubSubType>();
  throw DecodeError("'" + name + "' is not a Talus contract type");
}

}  // namespace

void deserialize_raw(void* out, const std::string& type_name, const uint8_t* data, std::size_t size) {
  if (size < 4)
    throw DecodeError(type_name + ": payload of " + std::to_string(size) + " bytes has no encapsulation header");
  if (data[0] != 0 || data[1] > 1) {
    throw DecodeError(type_name + ": encapsulation " + std::to_string(data[0] << 8 | data[1]) +
                      " is not XCDR1 plain CDR (CDR_BE/CDR_LE), the only one Fast DDS 2.9 writes");
  }
  // Cached per thread: the recorder decodes every sample it checks for sequence gaps.
  thread_local std::map<std::string, std::unique_ptr<eprosima::fastdds::dds::TopicDataType>> cache;
  thread_local eprosima::fastrtps::rtps::SerializedPayload_t payload;
  auto& ts = cache[type_name];
  if (!ts) ts = type_support(type_name);
  if (payload.max_size < size) payload.reserve(static_cast<uint32_t>(size));
  std::memcpy(payload.data, data, size);
  payload.length = static_cast<uint32_t>(size);
  bool ok = false;
  try {
    ok = ts->deserialize(&payload, out);
  } catch (const std::exception& e) {
    throw DecodeError(type_name + ": cannot decode payload of " + std::to_string(size) + " bytes: " + e.what());
  }
  if (!ok) throw DecodeError(type_name + ": payload of " + std::to_string(size) + " bytes is truncated");
}

std::vector<uint8_t> serialize_raw(void* in, const std::string& type_name) {
  auto ts = type_support(type_name);
  const uint32_t n = ts->getSerializedSizeProvider(in)();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(n);
  if (!ts->serialize(in, &payload)) throw DecodeError(type_name + ": serialization failed");
  return std::vector<uint8_t>(payload.data, payload.data + payload.length);
}

}  // namespace talus::wire
