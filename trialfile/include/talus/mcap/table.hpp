#pragma once
// Flattens decoded messages of one IDL type into table rows with a fixed column set:
// nested members as dotted names (truth.heel_position_m), arrays and sequences as name[i]
// (sequences also get name.length; bounded ones to their bound, unbounded ones to the longest
// seen in observe()). Units come from the Talus field-name suffixes (_m, _rad, _ns, ...).
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "talus/mcap/idl.hpp"

namespace talus::mcap {

struct TableColumn {
  std::string name;
  std::string unit;  // "" when the name carries none
  std::string type;  // IDL type: "double", "int64", "uint32", "boolean", "string", "enum", ...
};

// Unit of a Talus field name by its suffix ("heel_position_m" -> "m"), or "".
std::string unit_of(const std::string& field_name);

class TableLayout {
 public:
  explicit TableLayout(const idl::Type& root);
  // First pass over messages whose type has unbounded sequences (no-op otherwise).
  void observe(const nlohmann::json& message);
  bool needs_observation() const { return has_unbounded_; }
  // Fixes the columns (after observe()).
  const std::vector<TableColumn>& columns();
  // One row: cells in column order ("" for elements past a sequence's length).
  void row(const nlohmann::json& message, std::vector<std::string>& cells);

 private:
  void build(const idl::Type& t, const std::string& name, const std::string& key, int depth);
  void fill(const idl::Type& t, const nlohmann::json& v, const std::string& key, std::vector<std::string>& cells,
            std::size_t& col, int depth);
  std::size_t width(const idl::Type& t, const std::string& key, int depth);
  void observe_value(const idl::Type& t, const nlohmann::json& v, const std::string& key, int depth);
  const idl::Type& root_;
  bool has_unbounded_ = false;
  bool built_ = false;
  std::map<std::string, uint64_t> longest_;  // unbounded sequence key -> longest length seen
  std::vector<TableColumn> columns_;
};

// A cell for a scalar JSON value: numbers round-trip exactly, strings as they are.
std::string cell_text(const nlohmann::json& v);
// RFC 4180 quoting where needed.
std::string csv_escape(const std::string& s);

}  // namespace talus::mcap
