#include "talus/mcap/idl.hpp"

#include <cctype>
#include <cstdlib>
#include <functional>
#include <optional>

namespace talus::mcap::idl {

const char* Type::enumerator_name(uint32_t value) const {
  for (const auto& [n, v] : enumerators) {
    if (v == value) return n.c_str();
  }
  return nullptr;
}

bool is_primitive(Kind k) { return k <= Kind::Float64; }

std::size_t primitive_size(Kind k) {
  switch (k) {
    case Kind::Bool:
    case Kind::Char:
    case Kind::Octet:
    case Kind::Int8:
    case Kind::UInt8:
      return 1;
    case Kind::Int16:
    case Kind::UInt16:
      return 2;
    case Kind::Int32:
    case Kind::UInt32:
    case Kind::Float32:
    case Kind::Enum:
      return 4;
    case Kind::Int64:
    case Kind::UInt64:
    case Kind::Float64:
      return 8;
    default:
      return 0;
  }
}

namespace {

struct Token {
  enum T { Ident, Number, Punct, End } t = End;
  std::string s;
  int line = 1, col = 1;
};

class Lexer {
 public:
  Lexer(const std::string& text, const std::string& source) : s_(text), src_(source) {}
  Token next() {
    skip();
    Token k;
    k.line = line_;
    k.col = col_;
    if (i_ >= s_.size()) return k;
    const char c = s_[i_];
    if (std::isalpha(static_cast<unsigned char>(c)) || c == '_') {
      k.t = Token::Ident;
      while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '_')) k.s += get();
      return k;
    }
    if (std::isdigit(static_cast<unsigned char>(c))) {
      k.t = Token::Number;
      while (i_ < s_.size() && (std::isalnum(static_cast<unsigned char>(s_[i_])) || s_[i_] == '.')) k.s += get();
      return k;
    }
    if (c == '"') {  // string literals only appear in annotations; keep them whole
      k.t = Token::Punct;
      k.s += get();
      while (i_ < s_.size() && s_[i_] != '"') k.s += get();
      if (i_ < s_.size()) k.s += get();
      return k;
    }
    k.t = Token::Punct;
    if (c == ':' && i_ + 1 < s_.size() && s_[i_ + 1] == ':') {
      get();
      get();
      k.s = "::";
      return k;
    }
    if (c == '#') {
      throw SchemaError(
          src_ + ":" + std::to_string(line_) + ":" + std::to_string(col_) +
          ": preprocessor directive in schema (omgidl schema data must be self-contained, without #include)");
    }
    k.s = std::string(1, get());
    return k;
  }

 private:
  char get() {
    const char c = s_[i_++];
    if (c == '\n') {
      ++line_;
      col_ = 1;
    } else {
      ++col_;
    }
    return c;
  }
  void skip() {
    while (i_ < s_.size()) {
      const char c = s_[i_];
      if (std::isspace(static_cast<unsigned char>(c))) {
        get();
      } else if (c == '/' && i_ + 1 < s_.size() && s_[i_ + 1] == '/') {
        while (i_ < s_.size() && s_[i_] != '\n') get();
      } else if (c == '/' && i_ + 1 < s_.size() && s_[i_ + 1] == '*') {
        get();
        get();
        while (i_ < s_.size() && !(s_[i_] == '*' && i_ + 1 < s_.size() && s_[i_ + 1] == '/')) get();
        if (i_ < s_.size()) {
          get();
          get();
        }
      } else {
        break;
      }
    }
  }
  const std::string& s_;
  const std::string& src_;
  std::size_t i_ = 0;
  int line_ = 1, col_ = 1;
};

}  // namespace

class Parser {
 public:
  Parser(const std::string& text, const std::string& source, Schema& out)
      : lex_(text, source), src_(source), out_(out) {
    advance();
  }

  void parse() {
    while (tok_.t != Token::End) definition();
  }

 private:
  [[noreturn]] void fail(const std::string& msg) const {
    throw SchemaError(src_ + ":" + std::to_string(tok_.line) + ":" + std::to_string(tok_.col) + ": " + msg);
  }
  void advance() { tok_ = lex_.next(); }
  bool is(const char* s) const { return tok_.t != Token::End && tok_.s == s; }
  void expect(const char* s) {
    if (!is(s)) fail(std::string("expected '") + s + "' but found " + describe());
    advance();
  }
  std::string describe() const { return tok_.t == Token::End ? "the end of the schema" : "'" + tok_.s + "'"; }
  std::string ident(const char* what) {
    if (tok_.t != Token::Ident) fail(std::string("expected ") + what + " but found " + describe());
    std::string s = tok_.s;
    advance();
    return s;
  }
  std::string scope_prefix() const {
    std::string p;
    for (const auto& m : scope_) p += m + "::";
    return p;
  }

  struct Annotations {
    bool has_value = false;
    uint32_t value = 0;
    Extensibility ext = Extensibility::Final;
    bool ext_set = false;
  };
  Annotations annotations() {
    Annotations a;
    while (is("@")) {
      advance();
      const std::string name = ident("an annotation name");
      std::string arg;
      if (is("(")) {
        int depth = 0;
        do {
          if (is("(")) ++depth;
          else if (is(")")) --depth;
          else arg += tok_.s;
          if (tok_.t == Token::End) fail("unterminated annotation @" + name);
          advance();
        } while (depth > 0);
      }
      if (name == "value") {
        a.has_value = true;
        a.value = static_cast<uint32_t>(std::strtoul(arg.c_str(), nullptr, 0));
      } else if (name == "final") {
        a.ext = Extensibility::Final, a.ext_set = true;
      } else if (name == "appendable") {
        a.ext = Extensibility::Appendable, a.ext_set = true;
      } else if (name == "mutable") {
        a.ext = Extensibility::Mutable, a.ext_set = true;
      } else if (name == "extensibility") {
        a.ext_set = true;
        a.ext = arg == "MUTABLE"      ? Extensibility::Mutable
                : arg == "APPENDABLE" ? Extensibility::Appendable
                                      : Extensibility::Final;
      }
    }
    return a;
  }

  void definition() {
    const Annotations a = annotations();
    if (is(";")) {
      advance();
      return;
    }
    if (tok_.t != Token::Ident) fail("expected a definition but found " + describe());
    if (is("module")) {
      advance();
      scope_.push_back(ident("a module name"));
      expect("{");
      while (!is("}")) {
        if (tok_.t == Token::End) fail("module '" + scope_.back() + "' is not closed");
        definition();
      }
      advance();
      if (is(";")) advance();
      scope_.pop_back();
    } else if (is("struct")) {
      advance();
      struct_def(a);
    } else if (is("enum")) {
      advance();
      enum_def();
    } else if (is("typedef")) {
      advance();
      const Type* t = type_spec();
      const std::string name = ident("a typedef name");
      const Type* full = arrays(t);
      if (named_in_scope(name)) fail("'" + name + "' is already defined");
      out_.named_[scope_prefix() + name] = const_cast<Type*>(full);
      expect(";");
    } else if (is("const")) {
      advance();
      type_spec();
      const std::string name = ident("a constant name");
      expect("=");
      consts_[scope_prefix() + name] = int_expr();
      expect(";");
    } else if (is("union") || is("bitmask") || is("bitset") || is("interface") || is("valuetype")) {
      fail("'" + tok_.s + "' is not supported by the Talus CDR reader");
    } else {
      fail("expected module, struct, enum, typedef or const but found " + describe());
    }
  }

  bool named_in_scope(const std::string& n) const { return out_.named_.count(scope_prefix() + n) > 0; }

  void struct_def(const Annotations& a) {
    const std::string name = ident("a struct name");
    const std::string full = scope_prefix() + name;
    Type* t = nullptr;
    if (auto it = out_.named_.find(full); it != out_.named_.end()) {
      t = it->second;
      if (t->kind != Kind::Struct || t->defined) {
        if (is(";")) {
          advance();
          return;
        }
        fail("'" + full + "' is already defined");
      }
    } else {
      t = &out_.storage_.emplace_back();
      t->kind = Kind::Struct;
      t->name = full;
      t->defined = false;
      out_.named_[full] = t;
    }
    if (is(";")) {  // forward declaration
      advance();
      return;
    }
    if (is(":")) fail("struct inheritance is not supported by the Talus CDR reader");
    if (a.ext_set) t->extensibility = a.ext;
    expect("{");
    while (!is("}")) {
      if (tok_.t == Token::End) fail("struct '" + full + "' is not closed");
      annotations();
      const Type* ft = type_spec();
      while (true) {
        const std::string fname = ident("a member name");
        const Type* full_t = arrays(ft);
        for (const auto& f : t->fields) {
          if (f.name == fname) fail("member '" + fname + "' appears twice in '" + full + "'");
        }
        t->fields.push_back({fname, full_t});
        if (is(",")) {
          advance();
          continue;
        }
        break;
      }
      expect(";");
    }
    advance();
    expect(";");
    if (t->fields.empty()) fail("struct '" + full + "' has no members");
    t->defined = true;
  }

  void enum_def() {
    const std::string name = ident("an enum name");
    const std::string full = scope_prefix() + name;
    if (out_.named_.count(full)) fail("'" + full + "' is already defined");
    Type& t = out_.storage_.emplace_back();
    t.kind = Kind::Enum;
    t.name = full;
    expect("{");
    uint32_t next = 0;
    while (!is("}")) {
      const Annotations a = annotations();
      const std::string e = ident("an enumerator");
      const uint32_t v = a.has_value ? a.value : next;
      t.enumerators.emplace_back(e, v);
      next = v + 1;
      // Enumerators live in the enclosing scope, as constants.
      consts_[scope_prefix() + e] = v;
      if (is(",")) advance();
      else if (!is("}")) fail("expected ',' or '}' in enum '" + full + "' but found " + describe());
    }
    advance();
    expect(";");
    if (t.enumerators.empty()) fail("enum '" + full + "' has no enumerators");
    out_.named_[full] = &t;
  }

  uint64_t int_expr() {
    if (tok_.t == Token::Number) {
      char* end = nullptr;
      const uint64_t v = std::strtoull(tok_.s.c_str(), &end, 0);
      if (!end || *end) fail("'" + tok_.s + "' is not an integer");
      advance();
      return v;
    }
    const std::string n = scoped_name();
    if (auto v = lookup_const(n)) return *v;
    fail("'" + n + "' is not an integer constant");
  }

  std::optional<uint64_t> lookup_const(const std::string& n) const {
    if (n.rfind("::", 0) == 0) {
      auto it = consts_.find(n.substr(2));
      if (it != consts_.end()) return it->second;
      return std::nullopt;
    }
    for (int d = static_cast<int>(scope_.size()); d >= 0; --d) {
      std::string p;
      for (int i = 0; i < d; ++i) p += scope_[i] + "::";
      auto it = consts_.find(p + n);
      if (it != consts_.end()) return it->second;
    }
    return std::nullopt;
  }

  std::string scoped_name() {
    std::string n;
    if (is("::")) {
      n = "::";
      advance();
    }
    n += ident("a type name");
    while (is("::")) {
      advance();
      n += "::" + ident("a name after '::'");
    }
    return n;
  }

  const Type* resolve(const std::string& n) {
    if (n.rfind("::", 0) == 0) {
      auto it = out_.named_.find(n.substr(2));
      if (it != out_.named_.end()) return it->second;
    } else {
      for (int d = static_cast<int>(scope_.size()); d >= 0; --d) {
        std::string p;
        for (int i = 0; i < d; ++i) p += scope_[i] + "::";
        auto it = out_.named_.find(p + n);
        if (it != out_.named_.end()) return it->second;
      }
    }
    fail("unknown type '" + n + "' (every referenced type must be defined in the schema)");
  }

  const Type* primitive(Kind k, const std::string& spelling) {
    auto it = prims_.find(spelling);
    if (it != prims_.end()) return it->second;
    Type& t = out_.storage_.emplace_back();
    t.kind = k;
    t.name = spelling;
    prims_[spelling] = &t;
    return &t;
  }

  const Type* type_spec() {
    if (tok_.t != Token::Ident && !is("::")) fail("expected a type but found " + describe());
    const std::string w = tok_.s;
    static const std::map<std::string, Kind> simple = {
        {"boolean", Kind::Bool},  {"char", Kind::Char},      {"octet", Kind::Octet},   {"int8", Kind::Int8},
        {"uint8", Kind::UInt8},   {"int16", Kind::Int16},    {"uint16", Kind::UInt16}, {"short", Kind::Int16},
        {"int32", Kind::Int32},   {"uint32", Kind::UInt32},  {"int64", Kind::Int64},   {"uint64", Kind::UInt64},
        {"float", Kind::Float32}, {"double", Kind::Float64}, {"byte", Kind::Octet}};
    if (auto it = simple.find(w); it != simple.end()) {
      advance();
      return primitive(it->second, w);
    }
    if (w == "long") {
      advance();
      if (is("long")) {
        advance();
        return primitive(Kind::Int64, "long long");
      }
      if (is("double")) fail("'long double' is not supported by the Talus CDR reader");
      return primitive(Kind::Int32, "long");
    }
    if (w == "unsigned") {
      advance();
      if (is("short")) {
        advance();
        return primitive(Kind::UInt16, "unsigned short");
      }
      expect("long");
      if (is("long")) {
        advance();
        return primitive(Kind::UInt64, "unsigned long long");
      }
      return primitive(Kind::UInt32, "unsigned long");
    }
    if (w == "wstring" || w == "wchar" || w == "fixed" || w == "any" || w == "map") {
      fail("type '" + w + "' is not supported by the Talus CDR reader");
    }
    if (w == "string") {
      advance();
      uint64_t bound = 0;
      if (is("<")) {
        advance();
        bound = int_expr();
        expect(">");
      }
      Type& t = out_.storage_.emplace_back();
      t.kind = Kind::String;
      t.name = bound ? "string<" + std::to_string(bound) + ">" : "string";
      t.bound = bound;
      return &t;
    }
    if (w == "sequence") {
      advance();
      expect("<");
      const Type* e = type_spec();
      uint64_t bound = 0;
      if (is(",")) {
        advance();
        bound = int_expr();
      }
      expect(">");
      Type& t = out_.storage_.emplace_back();
      t.kind = Kind::Sequence;
      t.element = e;
      t.bound = bound;
      t.name = "sequence<" + e->name + (bound ? ", " + std::to_string(bound) : "") + ">";
      return &t;
    }
    return resolve(scoped_name());
  }

  const Type* arrays(const Type* t) {
    std::vector<uint64_t> dims;
    while (is("[")) {
      advance();
      dims.push_back(int_expr());
      if (dims.back() == 0) fail("array dimension 0");
      expect("]");
    }
    // a[2][3] is an array of 2 arrays of 3.
    for (auto it = dims.rbegin(); it != dims.rend(); ++it) {
      Type& a = out_.storage_.emplace_back();
      a.kind = Kind::Array;
      a.element = t;
      a.bound = *it;
      a.name = t->name + "[" + std::to_string(*it) + "]";
      t = &a;
    }
    return t;
  }

  Lexer lex_;
  std::string src_;
  Schema& out_;
  Token tok_;
  std::vector<std::string> scope_;
  std::map<std::string, uint64_t> consts_;
  std::map<std::string, Type*> prims_;
};

Schema Schema::parse(const std::string& text, const std::string& source) {
  Schema s;
  Parser p(text, source, s);
  p.parse();
  return s;
}

const Type* Schema::find(const std::string& scoped_name) const {
  const std::string n = scoped_name.rfind("::", 0) == 0 ? scoped_name.substr(2) : scoped_name;
  auto it = named_.find(n);
  return it == named_.end() ? nullptr : it->second;
}

const Type& Schema::root(const std::string& scoped_name) const {
  const Type* t = find(scoped_name);
  if (!t)
    throw SchemaError("the schema does not define '" + scoped_name +
                      "' (the schema name must be the type's ::-scoped name)");
  if (t->kind != Kind::Struct) throw SchemaError("'" + scoped_name + "' is not a struct");
  if (!t->defined) throw SchemaError("struct '" + scoped_name + "' is only forward-declared");
  return *t;
}

}  // namespace talus::mcap::idl
