#include "talus/record/raw_type.hpp"

#include <cstring>
#include <memory>
#include <stdexcept>

#include "talus/msg.hpp"

namespace talus::record {

RawType::RawType(const std::string& type_name, uint32_t max_size) {
  setName(type_name.c_str());
  m_typeSize = max_size;
  // The contracts are unkeyed (devices are told apart by topic); a keyed raw type would not
  // match them (topic kind NO_KEY vs WITH_KEY).
  m_isGetKeyDefined = false;
}

bool RawType::serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) {
  const auto& s = *static_cast<RawSample*>(data);
  if (s.bytes.size() < 4 || s.bytes.size() > payload->max_size) return false;
  std::memcpy(payload->data, s.bytes.data(), s.bytes.size());
  payload->length = static_cast<uint32_t>(s.bytes.size());
  payload->encapsulation = s.bytes[1] == 0x01 ? CDR_LE : CDR_BE;
  return true;
}

bool RawType::deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) {
  auto& s = *static_cast<RawSample*>(data);
  s.bytes.assign(payload->data, payload->data + payload->length);
  return true;
}

std::function<uint32_t()> RawType::getSerializedSizeProvider(void* data) {
  return [data]() { return static_cast<uint32_t>(static_cast<RawSample*>(data)->bytes.size()); };
}

void* RawType::createData() { return new RawSample(); }
void RawType::deleteData(void* data) { delete static_cast<RawSample*>(data); }
bool RawType::getKey(void*, eprosima::fastrtps::rtps::InstanceHandle_t*, bool) { return false; }

uint32_t max_serialized_size(const std::string& n) {
  std::unique_ptr<eprosima::fastdds::dds::TopicDataType> t;
  if (n == "talus::msg::SensorSample") t = std::make_unique<msg::SensorSamplePubSubType>();
  else if (n == "talus::msg::ActuatorCommand") t = std::make_unique<msg::ActuatorCommandPubSubType>();
  else if (n == "talus::msg::ControllerState") t = std::make_unique<msg::ControllerStatePubSubType>();
  else if (n == "talus::msg::SafetyStatus") t = std::make_unique<msg::SafetyStatusPubSubType>();
  else if (n == "talus::msg::SafetyEvent") t = std::make_unique<msg::SafetyEventPubSubType>();
  else if (n == "talus::msg::OperatorRequest") t = std::make_unique<msg::OperatorRequestPubSubType>();
  else if (n == "talus::msg::OperatorResponse") t = std::make_unique<msg::OperatorResponsePubSubType>();
  else if (n == "talus::msg::Heartbeat") t = std::make_unique<msg::HeartbeatPubSubType>();
  else throw std::invalid_argument("'" + n + "' is not a Talus contract type");
  return t->m_typeSize;
}

}  // namespace talus::record
