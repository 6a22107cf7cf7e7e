#include "talus/mcap/contracts.hpp"

#include <utility>

#include "talus/mcap/idl.hpp"

namespace talus::mcap::contracts {

const std::vector<std::pair<std::string, std::string>>& idl_texts();  // generated

const std::vector<ContractSchema>& all() {
  static const std::vector<ContractSchema> schemas = [] {
    std::string common;
    for (const auto& [file, text] : idl_texts()) {
      if (file == "Common.idl") common = text;
    }
    std::vector<ContractSchema> out;
    for (const auto& [file, text] : idl_texts()) {
      const idl::Schema s = idl::Schema::parse(text, file);
      for (const auto& [name, type] : s.named()) {
        if (type->kind != idl::Kind::Struct) continue;
        // A contract is a struct this file defines itself (not one it has inlined).
        const std::string def = "struct " + name.substr(name.rfind("::") + 2) + " {";
        const bool inlined = file != "Common.idl" && common.find(def) != std::string::npos;
        if (text.find(def) != std::string::npos && !inlined) out.push_back({name, file, text});
      }
    }
    return out;
  }();
  return schemas;
}

const ContractSchema* find(const std::string& type_name) {
  for (const auto& s : all()) {
    if (s.type_name == type_name) return &s;
  }
  return nullptr;
}

std::string software_version() { return TALUS_VERSION; }
std::string software_commit() { return TALUS_GIT_DESCRIBE; }

}  // namespace talus::mcap::contracts
