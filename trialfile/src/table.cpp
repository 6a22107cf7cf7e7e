#include "talus/mcap/table.hpp"

#include <charconv>
#include <functional>
#include <stdexcept>

namespace talus::mcap {

using idl::Kind;

std::string unit_of(const std::string& n) {
  // Longest suffix first: _mps2 before _mps before _m.
  static const std::vector<std::pair<std::string, std::string>> suffixes = {{"_mps2", "m/s^2"},  {"_radps2", "rad/s^2"},
                                                                            {"_radps", "rad/s"}, {"_mps", "m/s"},
                                                                            {"_nm", "N*m"},      {"_rad", "rad"},
                                                                            {"_deg", "deg"},     {"_ns", "ns"},
                                                                            {"_us", "us"},       {"_ms", "ms"},
                                                                            {"_kg", "kg"},       {"_hz", "Hz"},
                                                                            {"_m", "m"},         {"_n", "N"},
                                                                            {"_a", "A"},         {"_v", "V"},
                                                                            {"_s", "s"},         {"_counts", "counts"},
                                                                            {"_adc", "counts"}};
  for (const auto& [suffix, unit] : suffixes) {
    if (n.size() > suffix.size() && n.compare(n.size() - suffix.size(), suffix.size(), suffix) == 0) return unit;
  }
  return "";
}

TableLayout::TableLayout(const idl::Type& root) : root_(root) {
  std::function<bool(const idl::Type&, int)> unbounded = [&](const idl::Type& t, int d) -> bool {
    if (d > 64) throw std::runtime_error("type '" + root.name + "' nests deeper than 64 levels");
    if (t.kind == Kind::Sequence) return t.bound == 0 || unbounded(*t.element, d + 1);
    if (t.kind == Kind::Array) return unbounded(*t.element, d + 1);
    if (t.kind == Kind::Struct) {
      for (const auto& f : t.fields) {
        if (unbounded(*f.type, d + 1)) return true;
      }
    }
    return false;
  };
  has_unbounded_ = unbounded(root, 0);
}

void TableLayout::observe_value(const idl::Type& t, const nlohmann::json& v, const std::string& key, int depth) {
  if (depth > 64) return;
  if (t.kind == Kind::Struct) {
    for (const auto& f : t.fields) {
      if (v.contains(f.name)) observe_value(*f.type, v.at(f.name), key + "." + f.name, depth + 1);
    }
  } else if ((t.kind == Kind::Sequence || t.kind == Kind::Array) && v.is_array()) {
    if (t.kind == Kind::Sequence && t.bound == 0) {
      auto& l = longest_[key];
      l = std::max<uint64_t>(l, v.size());
    }
    for (const auto& e : v) observe_value(*t.element, e, key + "[]", depth + 1);
  }
}

void TableLayout::observe(const nlohmann::json& m) {
  if (has_unbounded_) observe_value(root_, m, "", 0);
}

void TableLayout::build(const idl::Type& t, const std::string& name, const std::string& key, int depth) {
  if (depth > 64) throw std::runtime_error("type '" + root_.name + "' nests deeper than 64 levels");
  if (columns_.size() > 100000) throw std::runtime_error("type '" + root_.name + "' flattens to over 100000 columns");
  switch (t.kind) {
    case Kind::Struct:
      for (const auto& f : t.fields) {
        build(*f.type, name.empty() ? f.name : name + "." + f.name, key + "." + f.name, depth + 1);
      }
      return;
    case Kind::Array:
      for (uint64_t i = 0; i < t.bound; ++i)
        build(*t.element, name + "[" + std::to_string(i) + "]", key + "[]", depth + 1);
      return;
    case Kind::Sequence: {
      columns_.push_back({name + ".length", "", "uint32"});
      const uint64_t n = t.bound ? t.bound : longest_[key];
      for (uint64_t i = 0; i < n; ++i) build(*t.element, name + "[" + std::to_string(i) + "]", key + "[]", depth + 1);
      return;
    }
    default: {
      // The unit belongs to the innermost member name: "latched_trips[3].value" has none.
      std::string leaf = name;
      const auto dot = leaf.rfind('.');
      if (dot != std::string::npos) leaf = leaf.substr(dot + 1);
      const auto br = leaf.find('[');
      if (br != std::string::npos) leaf = leaf.substr(0, br);
      std::string type = t.kind == Kind::Enum ? "enum" : t.kind == Kind::String ? "string" : t.name;
      if (t.kind == Kind::Bool) type = "boolean";
      static const std::map<std::string, std::string> canonical = {
          {"long long", "int64"}, {"unsigned long long", "uint64"}, {"long", "int32"},  {"unsigned long", "uint32"},
          {"short", "int16"},     {"unsigned short", "uint16"},     {"float", "float"}, {"byte", "octet"}};
      if (auto it = canonical.find(type); it != canonical.end()) type = it->second;
      columns_.push_back({name, unit_of(leaf), type});
      return;
    }
  }
}

const std::vector<TableColumn>& TableLayout::columns() {
  if (!built_) {
    build(root_, "", "", 0);
    built_ = true;
  }
  return columns_;
}

std::string cell_text(const nlohmann::json& v) {
  if (v.is_string()) return v.get<std::string>();
  if (v.is_boolean()) return v.get<bool>() ? "1" : "0";
  if (v.is_number_unsigned()) return std::to_string(v.get<uint64_t>());
  if (v.is_number_integer()) return std::to_string(v.get<int64_t>());
  if (v.is_number_float()) {
    char b[64];
    const auto r = std::to_chars(b, b + sizeof b, v.get<double>());  // shortest exact round-trip
    return std::string(b, r.ptr);
  }
  return v.dump();
}

std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"\n\r") == std::string::npos) return s;
  std::string o = "\"";
  for (char c : s) {
    if (c == '"') o += '"';
    o += c;
  }
  return o + "\"";
}

void TableLayout::fill(const idl::Type& t, const nlohmann::json& v, const std::string& key,
                       std::vector<std::string>& cells, std::size_t& col, int depth) {
  switch (t.kind) {
    case Kind::Struct:
      for (const auto& f : t.fields) fill(*f.type, v.at(f.name), key + "." + f.name, cells, col, depth + 1);
      return;
    case Kind::Array:
      for (uint64_t i = 0; i < t.bound; ++i) fill(*t.element, v.at(i), key + "[]", cells, col, depth + 1);
      return;
    case Kind::Sequence: {
      const uint64_t n = t.bound ? t.bound : longest_[key];
      cells[col++] = std::to_string(v.size());
      if (v.size() > n) throw std::runtime_error(key + ": sequence longer than the table's columns");
      for (uint64_t i = 0; i < n; ++i) {
        if (i < v.size()) {
          fill(*t.element, v.at(i), key + "[]", cells, col, depth + 1);
        } else {
          col += width(*t.element, key + "[]", depth + 1);  // the missing element's columns stay empty
        }
      }
      return;
    }
    default:
      cells[col++] = cell_text(v);
      return;
  }
}

std::size_t TableLayout::width(const idl::Type& t, const std::string& key, int depth) {
  if (depth > 64) return 0;
  switch (t.kind) {
    case Kind::Struct: {
      std::size_t w = 0;
      for (const auto& f : t.fields) w += width(*f.type, key + "." + f.name, depth + 1);
      return w;
    }
    case Kind::Array:
      return static_cast<std::size_t>(t.bound) * width(*t.element, key + "[]", depth + 1);
    case Kind::Sequence:
      return 1 + static_cast<std::size_t>(t.bound ? t.bound : longest_[key]) * width(*t.element, key + "[]", depth + 1);
    default:
      return 1;
  }
}

void TableLayout::row(const nlohmann::json& m, std::vector<std::string>& cells) {
  const auto& c = columns();
  cells.assign(c.size(), std::string());
  std::size_t col = 0;
  fill(root_, m, "", cells, col, 0);
}

}  // namespace talus::mcap
