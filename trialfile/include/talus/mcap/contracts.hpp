#pragma once
// The Talus contracts as MCAP sees them: omgidl schemas, i.e. the IDL text of each type with
// Common.idl inlined, so a file needs nothing else. No DDS: the typed (de)serialization of
// payloads as on the wire is the DDS type support's (talus/wire.hpp in services/).
#include <string>
#include <vector>

namespace talus::mcap::contracts {

inline constexpr const char* kSchemaEncoding = "omgidl";
inline constexpr const char* kMessageEncoding = "cdr";

struct ContractSchema {
  std::string type_name;  // "talus::msg::SensorSample" (the schema name)
  std::string idl_file;   // "SensorSample.idl"
  std::string idl;        // self-contained IDL text (the schema data)
};

// Every struct type defined in idl/, with the text of the file that defines it.
const std::vector<ContractSchema>& all();
// nullptr if `type_name` is not a Talus contract type.
const ContractSchema* find(const std::string& type_name);

// Software identity written into recordings.
std::string software_version();  // "0.1.0"
std::string software_commit();   // git describe at build time

}  // namespace talus::mcap::contracts
