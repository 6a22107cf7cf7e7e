#include "talus/mcap/table_reader.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace talus::mcap {

using idl::Kind;
using idl::Type;

namespace {

nlohmann::json number(double d) {  // as cdr::decode writes doubles
  if (std::isnan(d)) return "nan";
  if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
  return d;
}

const char* int_name(Kind k) {
  switch (k) {
    case Kind::Int8:
      return "an int8";
    case Kind::UInt8:
    case Kind::Octet:
      return "a uint8";
    case Kind::Int16:
      return "an int16";
    case Kind::UInt16:
      return "a uint16";
    case Kind::Int32:
      return "an int32";
    case Kind::UInt32:
      return "a uint32";
    case Kind::Int64:
      return "an int64";
    default:
      return "a uint64";
  }
}

template <typename T>
bool parse_whole(const std::string& t, T& v) {
  const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
  return ec == std::errc() && end == t.data() + t.size();
}

nlohmann::json parse_integer(const std::string& t, Kind k) {
  const bool is_unsigned =
      k == Kind::UInt8 || k == Kind::Octet || k == Kind::UInt16 || k == Kind::UInt32 || k == Kind::UInt64;
  const int bits = static_cast<int>(8 * idl::primitive_size(k));
  if (is_unsigned) {
    uint64_t v = 0;
    const uint64_t max = bits == 64 ? std::numeric_limits<uint64_t>::max() : (uint64_t{1} << bits) - 1;
    if (!parse_whole(t, v) || v > max) {
      throw std::invalid_argument("'" + t + "' is not " + int_name(k) + " (0.." + std::to_string(max) + ")");
    }
    return v;
  }
  int64_t v = 0;
  const int64_t max = bits == 64 ? std::numeric_limits<int64_t>::max() : (int64_t{1} << (bits - 1)) - 1;
  if (!parse_whole(t, v) || v > max || v < -max - 1) {
    throw std::invalid_argument("'" + t + "' is not " + int_name(k) + " (" + std::to_string(-max - 1) + ".." +
                                std::to_string(max) + ")");
  }
  return v;
}

nlohmann::json parse_cell(const std::string& t, const Type& type) {
  switch (type.kind) {
    case Kind::Bool:
      if (t == "1" || t == "true") return true;
      if (t == "0" || t == "false") return false;
      throw std::invalid_argument("'" + t + "' is not a boolean (0, 1, true, false)");
    case Kind::Float32:
    case Kind::Float64: {
      if (t.empty()) throw std::invalid_argument("empty value");
      errno = 0;
      char* end = nullptr;
      const double x = std::strtod(t.c_str(), &end);
      if (end != t.c_str() + t.size()) throw std::invalid_argument("'" + t + "' is not a number");
      if (errno == ERANGE && std::isinf(x)) throw std::invalid_argument("'" + t + "' overflows a double");
      return number(x);
    }
    case Kind::Enum: {
      for (const auto& [name, value] : type.enumerators) {
        if (t == name) return value;
      }
      uint32_t v = 0;
      if (!parse_whole(t, v)) {
        throw std::invalid_argument("'" + t + "' is neither an enumerator name (" + type.enumerators.front().first +
                                    ", ...) nor its number");
      }
      if (!type.enumerator_name(v)) {
        throw std::invalid_argument("'" + t + "' is out of range for this enum (0.." +
                                    std::to_string(type.enumerators.back().second) + ")");
      }
      return v;
    }
    case Kind::String:
      if (type.bound && t.size() > type.bound) {
        throw std::invalid_argument("text of " + std::to_string(t.size()) + " chars exceeds the bound " +
                                    std::to_string(type.bound));
      }
      return t;
    case Kind::Char:
      if (t.size() != 1) throw std::invalid_argument("'" + t + "' is not one character");
      return t;
    default:
      return parse_integer(t, type.kind);
  }
}

// Splits "truth.heel_position_m" / "latched_trips[3].value" into names and indices.
struct Token {
  std::string name;
  std::vector<std::size_t> indices;
};
bool tokenize(const std::string& s, std::vector<Token>& out) {
  std::size_t i = 0;
  while (i < s.size()) {
    Token t;
    while (i < s.size() && s[i] != '.' && s[i] != '[') t.name += s[i++];
    if (t.name.empty()) return false;
    while (i < s.size() && s[i] == '[') {
      const auto close = s.find(']', i);
      if (close == std::string::npos) return false;
      std::size_t n = 0;
      if (!parse_whole(s.substr(i + 1, close - i - 1), n)) return false;
      t.indices.push_back(n);
      i = close + 1;
    }
    out.push_back(t);
    if (i < s.size()) {
      if (s[i] != '.') return false;
      ++i;
      if (i == s.size()) return false;
    }
  }
  return !out.empty();
}

}  // namespace

nlohmann::json zero_json(const Type& t) {
  switch (t.kind) {
    case Kind::Struct: {
      nlohmann::json o = nlohmann::json::object();
      for (const auto& f : t.fields) o[f.name] = zero_json(*f.type);
      return o;
    }
    case Kind::Array: {
      nlohmann::json a = nlohmann::json::array();
      for (uint64_t i = 0; i < t.bound; ++i) a.push_back(zero_json(*t.element));
      return a;
    }
    case Kind::Sequence:
      return nlohmann::json::array();
    case Kind::Bool:
      return false;
    case Kind::Enum:
      return t.enumerators.front().second;
    case Kind::String:
      return "";
    case Kind::Char:
      return std::string(1, '\0');
    case Kind::Float32:
    case Kind::Float64:
      return 0.0;
    case Kind::Int8:
    case Kind::Int16:
    case Kind::Int32:
    case Kind::Int64:
      return int64_t{0};
    default:
      return uint64_t{0};
  }
}

std::vector<std::string> split_csv_line(const std::string& line) {
  std::vector<std::string> cells;
  std::string cell;
  bool quoted = false, was_quoted = false;
  auto finish = [&] {
    if (!was_quoted) {  // blanks around an unquoted cell are not part of it
      const auto b = cell.find_first_not_of(" \t\r");
      const auto e = cell.find_last_not_of(" \t\r");
      cell = b == std::string::npos ? std::string() : cell.substr(b, e - b + 1);
    }
    cells.push_back(cell);
    cell.clear();
    was_quoted = false;
  };
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        cell += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        cell += c;
      }
    } else if (c == '"' && cell.find_first_not_of(" \t") == std::string::npos) {
      cell.clear();
      quoted = was_quoted = true;
    } else if (c == ',') {
      finish();
    } else if (!(was_quoted && (c == ' ' || c == '\t' || c == '\r'))) {
      cell += c;
    }
  }
  finish();
  return cells;
}

TableReader::TableReader(const Type& root, const std::vector<std::string>& header, const std::string& skip_prefix)
    : root_(root), zero_(zero_json(root)) {
  for (std::size_t i = 0; i < header.size(); ++i) {
    const std::string& name = header[i];
    if (!skip_prefix.empty() && name.rfind(skip_prefix, 0) == 0) {
      Column c;
      c.name = name;
      c.skipped = true;
      columns_.push_back(c);
      continue;
    }
    const auto seen = by_name_.find(name);
    if (seen != by_name_.end()) {
      throw TableError(i, "column '" + name + "' appears twice (columns " + std::to_string(seen->second + 1) + " and " +
                              std::to_string(i + 1) + ")");
    }
    columns_.push_back(resolve(name, i));
    by_name_[name] = i;
  }
}

TableReader::Column TableReader::resolve(const std::string& name, std::size_t index) const {
  const std::string short_name =
      root_.name.substr(root_.name.rfind("::") == std::string::npos ? 0 : root_.name.rfind("::") + 2);
  auto unknown = [&] {
    return TableError(index, "column " + std::to_string(index + 1) + " '" + name + "' is not a " + short_name +
                                 " field (names are IDL member paths such as " +
                                 (root_.fields.empty() ? std::string("a.b") : root_.fields.front().name) + ")");
  };
  std::vector<Token> tokens;
  if (!tokenize(name, tokens)) throw unknown();
  Column c;
  c.name = name;
  const Type* t = &root_;
  for (std::size_t k = 0; k < tokens.size(); ++k) {
    const Token& tok = tokens[k];
    if (t->kind == Kind::Sequence && tok.name == "length" && tok.indices.empty() && k + 1 == tokens.size()) {
      c.path.push_back({Step::Length, "", 0, t->element});
      c.type = t;
      return c;
    }
    if (t->kind != Kind::Struct) throw unknown();
    const idl::Field* field = nullptr;
    for (const auto& f : t->fields) {
      if (f.name == tok.name) field = &f;
    }
    if (!field) throw unknown();
    c.path.push_back({Step::Member, tok.name, 0, nullptr});
    t = field->type;
    for (const std::size_t i : tok.indices) {
      if (t->kind != Kind::Array && t->kind != Kind::Sequence) throw unknown();
      if (t->bound && i >= t->bound) throw unknown();
      c.in_sequence = c.in_sequence || t->kind == Kind::Sequence;
      c.path.push_back({Step::Index, "", i, t->element});
      t = t->element;
    }
  }
  if (t->kind == Kind::Struct || t->kind == Kind::Array || t->kind == Kind::Sequence) throw unknown();
  c.type = t;
  return c;
}

bool TableReader::has_column(const std::string& name) const { return by_name_.count(name) > 0; }

nlohmann::json TableReader::row(const std::vector<std::string>& cells) const {
  nlohmann::json m = zero_;
  struct Length {
    nlohmann::json* sequence;
    const Type* element;
    uint64_t n;
  };
  std::vector<Length> lengths;  // sequences whose length a column gives
  for (std::size_t i = 0; i < columns_.size() && i < cells.size(); ++i) {
    const Column& c = columns_[i];
    if (c.skipped || (c.in_sequence && cells[i].empty())) continue;
    try {
      nlohmann::json* at = &m;
      for (const Step& s : c.path) {
        if (s.kind == Step::Member) {
          at = &(*at)[s.member];
        } else if (s.kind == Step::Index) {
          // A sequence grows to hold the element (zero values before it).
          while (at->size() <= s.index) at->push_back(zero_json(*s.element));
          at = &(*at)[s.index];
        }
      }
      if (c.path.back().kind == Step::Length) {
        uint64_t n = 0;
        if (!parse_whole(cells[i], n) || (c.type->bound && n > c.type->bound)) {
          throw std::invalid_argument("'" + cells[i] + "' is not a sequence length (0.." +
                                      (c.type->bound ? std::to_string(c.type->bound) : std::string("n")) + ")");
        }
        lengths.push_back({at, c.type->element, n});
      } else {
        *at = parse_cell(cells[i], *c.type);
      }
    } catch (const std::invalid_argument& e) {
      throw TableError(i, "column " + std::to_string(i + 1) + " (" + c.name + "): " + e.what());
    }
  }
  for (const auto& l : lengths) {
    while (l.sequence->size() > l.n) l.sequence->erase(l.sequence->size() - 1);
    while (l.sequence->size() < l.n) l.sequence->push_back(zero_json(*l.element));
  }
  return m;
}

}  // namespace talus::mcap
