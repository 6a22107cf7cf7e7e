#pragma once
// The OMG IDL 4 subset that omgidl schemas of CDR messages use: modules, structs, enums,
// typedefs, integer consts, primitive types, bounded/unbounded strings and sequences, fixed
// arrays, annotations (@key, @value(n), @final/@appendable/@mutable). Errors carry
// "<source>:<line>:<col>". No preprocessor: MCAP omgidl schema data must be self-contained.
#include <cstdint>
#include <deque>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace talus::mcap::idl {

class SchemaError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

enum class Kind {
  Bool,
  Char,
  Octet,
  Int8,
  UInt8,
  Int16,
  UInt16,
  Int32,
  UInt32,
  Int64,
  UInt64,
  Float32,
  Float64,
  String,
  Enum,
  Struct,
  Sequence,
  Array
};
enum class Extensibility { Final, Appendable, Mutable };

struct Type;
struct Field {
  std::string name;
  const Type* type = nullptr;
};

struct Type {
  Kind kind = Kind::Struct;
  std::string name;                                           // scoped name for structs/enums, else spelling
  std::vector<Field> fields;                                  // Struct
  std::vector<std::pair<std::string, uint32_t>> enumerators;  // Enum
  const Type* element = nullptr;                              // Sequence / Array
  uint64_t bound = 0;                                         // String/Sequence bound (0 = none), Array length
  Extensibility extensibility = Extensibility::Final;
  bool defined = true;                                // false: forward-declared only
  const char* enumerator_name(uint32_t value) const;  // nullptr if not an enumerator
};

bool is_primitive(Kind k);
std::size_t primitive_size(Kind k);  // 1, 2, 4 or 8

class Schema {
 public:
  // Parses `text`; `source` names it in errors (e.g. "schema talus::msg::SensorSample").
  static Schema parse(const std::string& text, const std::string& source);
  // "talus::msg::SensorSample" or "::talus::msg::SensorSample"; nullptr if absent.
  const Type* find(const std::string& scoped_name) const;
  // find() that must yield a defined struct; SchemaError otherwise.
  const Type& root(const std::string& scoped_name) const;
  const std::map<std::string, Type*>& named() const { return named_; }

  Schema() = default;
  Schema(Schema&&) = default;
  Schema& operator=(Schema&&) = default;

 private:
  friend class Parser;
  std::deque<Type> storage_;
  std::map<std::string, Type*> named_;
};

}  // namespace talus::mcap::idl
