#pragma once
// A contract as on the wire: its CDR payload exactly as the DDS type support writes it (4-byte
// encapsulation header included), for recordings and for tests.
//
//   std::vector<uint8_t> bytes = talus::wire::serialize(sample);
//   talus::wire::deserialize(bytes.data(), bytes.size(), sample);   // throws DecodeError
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "talus/msg.hpp"

namespace talus::wire {

class DecodeError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Raw CDR <-> contract type by its type name. Throws DecodeError naming the type and reason.
void deserialize_raw(void* out, const std::string& type_name, const uint8_t* data, std::size_t size);
std::vector<uint8_t> serialize_raw(void* in, const std::string& type_name);

template <typename T>
std::string type_name() {
  return T::kTypeName;  // "talus::msg::SensorSample", the name its type support registers
}
template <typename T>
void deserialize(const uint8_t* data, std::size_t size, T& out) {
  static const std::string name = type_name<T>();
  deserialize_raw(&out, name, data, size);
}
template <typename T>
std::vector<uint8_t> serialize(const T& in) {
  static const std::string name = type_name<T>();
  return serialize_raw(const_cast<T*>(&in), name);
}

// Checks that a recorded message (talus::mcap::MessageView) is a `T` by its channel's schema
// name, then decodes it.
template <typename View, typename T>
void decode(const View& m, T& out) {
  static const std::string want = type_name<T>();
  if (!m.schema || m.schema->name != want) {
    throw DecodeError("message on " + (m.channel ? m.channel->topic : std::string("?")) + " has schema '" +
                      (m.schema ? m.schema->name : std::string("(none)")) + "', expected '" + want + "'");
  }
  deserialize(m.data, m.size, out);
}

}  // namespace talus::wire
