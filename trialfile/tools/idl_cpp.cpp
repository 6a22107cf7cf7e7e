// talus-idl-cpp: the contract types of one idl/ file as plain C++ without DDS, with the API
// fastddsgen 2.x gives them (talus::msg::SensorSample, accessors x() / x(v), enums), plus their
// CDR (de)serialization with fastcdr for the DDS type support. Run by idl/CMakeLists.txt:
//
//   talus-idl-cpp --idl-dir idl --file SensorSample.idl
//                 --header  <contracts>/talus/msg/SensorSample.hpp   (no DDS: talus_contracts)
//                 --cdr     <dds>/SensorSampleCdr.cxx                 (fastcdr: talus_msgs)
//                 --shim    <dds>/SensorSample.h   (what fastddsgen's PubSubTypes include)
//
// The serialization statements and size formulas are fastddsgen 2.3's, member by member, so
// the bytes on the wire and the type sizes Fast DDS sees are the same as with its own classes.
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <iostream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "talus/mcap/idl.hpp"

namespace idl = talus::mcap::idl;
using idl::Kind;
using idl::Type;

namespace {

[[noreturn]] void die(const std::string& m) {
  std::cerr << "talus-idl-cpp: " << m << "\n";
  std::exit(1);
}

std::string read(const std::string& path) {
  std::ifstream in(path);
  if (!in) die("cannot read " + path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void write(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out) die("cannot write " + path);
}

// The file with every #include "X.idl" replaced by X (recursively); `included` gets each X.
std::string inline_includes(const std::string& dir, const std::string& file, std::vector<std::string>& included) {
  std::string text = read(dir + "/" + file);
  static const std::regex inc("#include \"([A-Za-z0-9_]+)\\.idl\"");
  std::smatch m;
  while (std::regex_search(text, m, inc)) {
    const std::string stem = m[1];
    included.push_back(stem);
    std::vector<std::string> nested;
    const std::string body = inline_includes(dir, stem + ".idl", nested);
    included.insert(included.end(), nested.begin(), nested.end());
    text = m.prefix().str() + body + m.suffix().str();
  }
  return text;
}

std::string short_name(const std::string& scoped) { return scoped.substr(scoped.rfind("::") + 2); }

bool scalar(const Type& t) { return idl::is_primitive(t.kind) || t.kind == Kind::Enum; }

std::size_t scalar_size(const Type& t) { return t.kind == Kind::Enum ? 4 : idl::primitive_size(t.kind); }

std::string cpp(const Type& t) {
  switch (t.kind) {
    case Kind::Bool:
      return "bool";
    case Kind::Char:
      return "char";
    case Kind::Octet:
    case Kind::UInt8:
      return "uint8_t";
    case Kind::Int8:
      return "int8_t";
    case Kind::Int16:
      return "int16_t";
    case Kind::UInt16:
      return "uint16_t";
    case Kind::Int32:
      return "int32_t";
    case Kind::UInt32:
      return "uint32_t";
    case Kind::Int64:
      return "int64_t";
    case Kind::UInt64:
      return "uint64_t";
    case Kind::Float32:
      return "float";
    case Kind::Float64:
      return "double";
    case Kind::Enum:
    case Kind::Struct:
      return t.name;
    case Kind::String:
      return t.bound ? "talus::msg::FixedString<" + std::to_string(t.bound) + ">" : "std::string";
    case Kind::Sequence:
      return "std::vector<" + cpp(*t.element) + ">";
    case Kind::Array:
      return "std::array<" + cpp(*t.element) + ", " + std::to_string(t.bound) + ">";
  }
  die("unknown type kind");
}

// What this generator (and fastddsgen's statements it reproduces) handles.
void check_supported(const Type& owner, const idl::Field& f) {
  const Type& t = *f.type;
  if (t.kind == Kind::Sequence || t.kind == Kind::Array) {
    const Type& e = *t.element;
    if (!(idl::is_primitive(e.kind) || e.kind == Kind::Struct)) {
      die(owner.name + "." + f.name + ": sequences and arrays of enums, strings or sequences are not supported");
    }
  }
  if (owner.extensibility != idl::Extensibility::Final) die(owner.name + ": only @final structs are supported");
}

// ---- sizes, fastddsgen 2.3's formulas --------------------------------------------------

const char* kAlign = "eprosima::fastcdr::Cdr::alignment";

std::string scalar_size_stmt(std::size_t s) {
  return "    current_alignment += " + std::to_string(s) + " + " + kAlign + "(current_alignment, " + std::to_string(s) +
         ");\n";
}

std::string max_size(const idl::Field& f) {
  const Type& t = *f.type;
  if (scalar(t)) return scalar_size_stmt(scalar_size(t));
  switch (t.kind) {
    case Kind::String:
      return "    current_alignment += 4 + " + std::string(kAlign) + "(current_alignment, 4) + " +
             std::to_string(t.bound ? t.bound : 255) + " + 1;\n";
    case Kind::Struct:
      return "    current_alignment += " + t.name + "::getMaxCdrSerializedSize(current_alignment);\n";
    case Kind::Sequence: {
      const Type& e = *t.element;
      const std::string n = std::to_string(t.bound ? t.bound : 100);
      std::string s = scalar_size_stmt(4);
      if (scalar(e)) {
        const std::string es = std::to_string(scalar_size(e));
        return s + "    current_alignment += (" + n + " * " + es + ") + " + kAlign + "(current_alignment, " + es +
               ");\n";
      }
      return s + "    for (size_t a = 0; a < " + n + "; ++a) {\n      current_alignment += " + e.name +
             "::getMaxCdrSerializedSize(current_alignment);\n    }\n";
    }
    case Kind::Array: {
      const Type& e = *t.element;
      const std::string n = std::to_string(t.bound);
      if (scalar(e)) {
        const std::string es = std::to_string(scalar_size(e));
        return "    current_alignment += ((" + n + ") * " + es + ") + " + kAlign + "(current_alignment, " + es + ");\n";
      }
      return "    for (size_t a = 0; a < " + n + "; ++a) {\n      current_alignment += " + e.name +
             "::getMaxCdrSerializedSize(current_alignment);\n    }\n";
    }
    default:
      die("unsupported member " + f.name);
  }
}

std::string actual_size(const idl::Field& f) {
  const Type& t = *f.type;
  const std::string v = "data." + f.name + "()";
  if (scalar(t)) return scalar_size_stmt(scalar_size(t));
  switch (t.kind) {
    case Kind::String:
      return "    current_alignment += 4 + " + std::string(kAlign) + "(current_alignment, 4) + " + v + ".size() + 1;\n";
    case Kind::Struct:
      return "    current_alignment += " + t.name + "::getCdrSerializedSize(" + v + ", current_alignment);\n";
    case Kind::Sequence:
    case Kind::Array: {
      const Type& e = *t.element;
      std::string s = t.kind == Kind::Sequence ? scalar_size_stmt(4) : "";
      if (scalar(e)) {
        const std::string es = std::to_string(scalar_size(e));
        const std::string n = t.kind == Kind::Sequence ? v + ".size()" : "(" + std::to_string(t.bound) + ")";
        return s + "    if (" + n + " > 0) {\n      current_alignment += (" + n + " * " + es + ") + " + kAlign +
               "(current_alignment, " + es + ");\n    }\n";
      }
      return s + "    for (size_t a = 0; a < " + v + ".size(); ++a) {\n      current_alignment += " + e.name +
             "::getCdrSerializedSize(" + v + ".at(a), current_alignment);\n    }\n";
    }
    default:
      die("unsupported member " + f.name);
  }
}

std::string serialize(const idl::Field& f) {
  const Type& t = *f.type;
  if (t.kind == Kind::Enum) return "  scdr << (uint32_t)m_" + f.name + ";\n";
  if (t.kind == Kind::String && t.bound) return "  scdr << m_" + f.name + ".c_str();\n";
  return "  scdr << m_" + f.name + ";\n";
}

std::string deserialize(const idl::Field& f) {
  const Type& t = *f.type;
  if (t.kind == Kind::Enum) {
    return "  {\n    uint32_t enum_value = 0;\n    dcdr >> enum_value;\n    m_" + f.name + " = (" + t.name +
           ")enum_value;\n  }\n";
  }
  if (t.kind == Kind::String && t.bound) {
    return "  talus::msg::deserialize_bounded(dcdr, m_" + f.name + ");\n";
  }
  return "  dcdr >> m_" + f.name + ";\n";
}

// ---- the class ----------------------------------------------------------------------------

std::string accessors(const idl::Field& f) {
  const std::string T = cpp(*f.type), n = f.name, m = "m_" + f.name;
  if (scalar(*f.type)) {
    return "  void " + n + "(" + T + " v) { " + m + " = v; }\n  " + T + " " + n + "() const { return " + m + "; }\n  " +
           T + "& " + n + "() { return " + m + "; }\n";
  }
  return "  void " + n + "(const " + T + "& v) { " + m + " = v; }\n  void " + n + "(" + T + "&& v) { " + m +
         " = std::move(v); }\n  const " + T + "& " + n + "() const { return " + m + "; }\n  " + T + "& " + n +
         "() { return " + m + "; }\n";
}

std::string class_text(const Type& t) {
  const std::string S = short_name(t.name);
  std::string o = "class " + S + " {\n public:\n";
  o += "  static constexpr const char* kTypeName = \"" + t.name + "\";\n\n";
  o += "  bool operator==(const " + S + "& x) const {\n    return ";
  for (std::size_t i = 0; i < t.fields.size(); ++i) {
    o += (i ? " &&\n           " : "") + std::string("m_") + t.fields[i].name + " == x.m_" + t.fields[i].name;
  }
  o += ";\n  }\n  bool operator!=(const " + S + "& x) const { return !(*this == x); }\n\n";
  for (const auto& f : t.fields) o += accessors(f);
  o += "\n  // Every member in IDL order as v(name, member&): codecs that work by member name\n"
       "  // (talus_trialfile) and tests walk the type with it.\n";
  for (const char* cv : {"", " const"}) {
    o += "  template <class V>\n  void for_each_field(V&& v)" + std::string(cv) + " {\n";
    for (const auto& f : t.fields) o += "    v(\"" + f.name + "\", m_" + f.name + ");\n";
    o += "  }\n";
  }
  o += "\n  // CDR (de)serialization for the DDS type support, defined in talus_msgs (" + S +
       "Cdr.cxx).\n"
       "  static size_t getMaxCdrSerializedSize(size_t current_alignment = 0);\n"
       "  static size_t getCdrSerializedSize(const " +
       S +
       "& data, size_t current_alignment = 0);\n"
       "  void serialize(eprosima::fastcdr::Cdr& cdr) const;\n"
       "  void deserialize(eprosima::fastcdr::Cdr& cdr);\n"
       "  static size_t getKeyMaxCdrSerializedSize(size_t current_alignment = 0);\n"
       "  static bool isKeyDefined();\n"
       "  void serializeKey(eprosima::fastcdr::Cdr& cdr) const;\n\n private:\n";
  for (const auto& f : t.fields) o += "  " + cpp(*f.type) + " m_" + f.name + "{};\n";
  return o + "};\n\n";
}

std::string enum_text(const Type& t) {
  std::string o = "enum " + short_name(t.name) + " : uint32_t {\n";
  for (std::size_t i = 0; i < t.enumerators.size(); ++i) {
    o += "  " + t.enumerators[i].first + " = " + std::to_string(t.enumerators[i].second) +
         (i + 1 < t.enumerators.size() ? ",\n" : "\n");
  }
  return o + "};\n\n";
}

std::string cdr_text(const Type& t) {
  const std::string S = t.name, s = short_name(t.name);
  std::string o = "size_t " + S +
                  "::getMaxCdrSerializedSize(size_t current_alignment) {\n"
                  "  size_t initial_alignment = current_alignment;\n";
  for (const auto& f : t.fields) o += max_size(f);
  o += "  return current_alignment - initial_alignment;\n}\n\n";
  o += "size_t " + S + "::getCdrSerializedSize(const " + S +
       "& data, size_t current_alignment) {\n"
       "  (void)data;\n  size_t initial_alignment = current_alignment;\n";
  for (const auto& f : t.fields) o += actual_size(f);
  o += "  return current_alignment - initial_alignment;\n}\n\n";
  o += "void " + S + "::serialize(eprosima::fastcdr::Cdr& scdr) const {\n";
  for (const auto& f : t.fields) o += serialize(f);
  o += "}\n\nvoid " + S + "::deserialize(eprosima::fastcdr::Cdr& dcdr) {\n";
  for (const auto& f : t.fields) o += deserialize(f);
  o += "}\n\n";
  o += "size_t " + S + "::getKeyMaxCdrSerializedSize(size_t current_alignment) { return current_alignment; }\n";
  o += "bool " + S + "::isKeyDefined() { return false; }\n";
  o += "void " + S + "::serializeKey(eprosima::fastcdr::Cdr& scdr) const { (void)scdr; }\n\n";
  return o;
}

// Types defined by `schema` but not by the included files, dependencies first.
std::vector<const Type*> local_types(const idl::Schema& schema, const std::set<std::string>& foreign) {
  std::vector<const Type*> order;
  std::set<const Type*> seen;
  std::function<void(const Type*)> visit = [&](const Type* t) {
    if (t->element) visit(t->element);
    if (t->kind != Kind::Struct && t->kind != Kind::Enum) return;
    if (foreign.count(t->name) || !seen.insert(t).second) return;
    for (const auto& f : t->fields) visit(f.type);
    order.push_back(t);
  };
  for (const auto& [name, t] : schema.named()) {
    if (name == t->name) visit(t);  // (typedef names map to the type they alias)
  }
  return order;
}

}  // namespace

int main(int argc, char** argv) {
  std::map<std::string, std::string> a;
  for (int i = 1; i + 1 < argc; i += 2) a[argv[i]] = argv[i + 1];
  for (const char* k : {"--idl-dir", "--file", "--header", "--cdr", "--shim"}) {
    if (!a.count(k)) die(std::string("missing ") + k + " (usage in the first lines of trialfile/tools/idl_cpp.cpp)");
  }
  const std::string file = a["--file"], stem = file.substr(0, file.rfind('.'));
  std::vector<std::string> included;
  const std::string text = inline_includes(a["--idl-dir"], file, included);
  if (text.find("@key") != std::string::npos) die(file + ": @key members are not supported (Talus topics are unkeyed)");

  std::set<std::string> foreign;
  for (const auto& inc : included) {
    std::vector<std::string> nested;
    const idl::Schema s = idl::Schema::parse(inline_includes(a["--idl-dir"], inc + ".idl", nested), inc + ".idl");
    for (const auto& [name, t] : s.named()) foreign.insert(t->name);
  }
  idl::Schema schema;
  try {
    schema = idl::Schema::parse(text, file);
  } catch (const idl::SchemaError& e) {
    die(e.what());
  }
  const auto types = local_types(schema, foreign);

  std::string h = "// Generated by talus-idl-cpp from idl/" + file +
                  ": the contract types as plain C++, no DDS.\n"
                  "// Same API as fastddsgen's classes; the DDS type support is talus_msgs.\n#pragma once\n\n"
                  "#include <array>\n#include <cstddef>\n#include <cstdint>\n#include <string>\n#include <utility>\n"
                  "#include <vector>\n\n#include \"talus/msg/fixed_string.hpp\"\n";
  for (const auto& inc : included) h += "#include \"talus/msg/" + inc + ".hpp\"\n";
  h += "\nnamespace eprosima::fastcdr {\nclass Cdr;\n}  // namespace eprosima::fastcdr\n\n";
  std::string ns;
  for (const Type* t : types) {
    const std::string tns = t->name.substr(0, t->name.rfind("::"));
    if (ns != tns) {
      if (!ns.empty()) h += "}  // namespace " + ns + "\n\n";
      ns = tns;
      h += "namespace " + ns + " {\n\n";
    }
    if (t->kind == Kind::Struct) {
      for (const auto& f : t->fields) check_supported(*t, f);
    }
    h += t->kind == Kind::Enum ? enum_text(*t) : class_text(*t);
  }
  if (!ns.empty()) h += "}  // namespace " + ns + "\n";
  write(a["--header"], h);

  std::string c = "// Generated by talus-idl-cpp from idl/" + file +
                  ": CDR (de)serialization of its contract types with fastcdr,\n"
                  "// statement for statement as fastddsgen 2.3 writes it, bounded strings without a temporary.\n"
                  "#include <fastcdr/Cdr.h>\n\n#include \"talus/msg/fixed_string_cdr.hpp\"\n#include \"talus/msg/" +
                  stem + ".hpp\"\n\n";
  for (const Type* t : types) {
    if (t->kind == Kind::Struct) c += cdr_text(*t);
  }
  write(a["--cdr"], c);

  write(a["--shim"], "// Generated by talus-idl-cpp: what fastddsgen's " + stem + "PubSubTypes.h and " + stem +
                         "TypeObject.cxx\n// include as \"" + stem +
                         ".h\": the contract types of talus_contracts.\n#pragma once\n"
                         "#ifndef eProsima_user_DllExport\n#define eProsima_user_DllExport\n#endif\n"
                         "#include \"talus/msg/" +
                         stem + ".hpp\"\n");
  return 0;
}
