#pragma once
// A Fast DDS type support that moves serialized payloads as they are: deserialize() copies
// the SerializedPayload bytes (4-byte encapsulation header included) and serialize() writes
// them back. Registered under a contract's type name (e.g. "talus::msg::SensorSample") it
// matches the typed endpoints of the other processes, so the recorder stores exactly what
// was on the wire and the replayer republishes exactly what was recorded.
#include <cstdint>
#include <string>
#include <vector>

#include <fastdds/dds/topic/TopicDataType.hpp>

namespace talus::record {

struct RawSample {
  std::vector<uint8_t> bytes;  // encapsulation header + CDR body
};

class RawType : public eprosima::fastdds::dds::TopicDataType {
 public:
  // `max_size`: the contract's largest serialized size (from its generated type support),
  // used by Fast DDS to size history buffers.
  RawType(const std::string& type_name, uint32_t max_size);
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override;
  bool deserialize(eprosima::fastrtps::rtps::SerializedPayload_t* payload, void* data) override;
  std::function<uint32_t()> getSerializedSizeProvider(void* data) override;
  void* createData() override;
  void deleteData(void* data) override;
  bool getKey(void* data, eprosima::fastrtps::rtps::InstanceHandle_t* handle, bool force_md5) override;
};

// The generated type support's m_typeSize for a contract type name (throws if unknown).
uint32_t max_serialized_size(const std::string& type_name);

}  // namespace talus::record
