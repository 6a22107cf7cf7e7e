#include "talus/mcap/cdr.hpp"

#include <cmath>
#include <cstring>

namespace talus::mcap::cdr {

using idl::Kind;
using idl::Type;

std::string encapsulation_name(uint16_t id) {
  switch (id) {
    case 0x0000:
      return "CDR_BE";
    case 0x0001:
      return "CDR_LE";
    case 0x0002:
      return "PL_CDR_BE";
    case 0x0003:
      return "PL_CDR_LE";
    case 0x0006:
    case 0x0010:
      return "CDR2_BE";
    case 0x0007:
    case 0x0011:
      return "CDR2_LE";
    case 0x0008:
    case 0x0014:
      return "D_CDR2_BE";
    case 0x0009:
    case 0x0015:
      return "D_CDR2_LE";
    case 0x000a:
    case 0x0012:
      return "PL_CDR2_BE";
    case 0x000b:
    case 0x0013:
      return "PL_CDR2_LE";
    default:
      return "unknown (0x" + [&] {
        char b[8];
        std::snprintf(b, sizeof b, "%04x", id);
        return std::string(b);
      }() + ")";
  }
}

namespace {

constexpr int kMaxDepth = 64;

class Decoder {
 public:
  Decoder(const uint8_t* p, std::size_t n, const DecodeOptions& o) : p_(p), n_(n), opt_(o) {
    if (n < 4) throw DecodeError("payload of " + std::to_string(n) + " bytes has no 4-byte encapsulation header");
    const uint16_t id = static_cast<uint16_t>(p[0] << 8 | p[1]);  // big-endian on the wire
    switch (id) {
      case 0x0000:
        little_ = false;
        break;
      case 0x0001:
        little_ = true;
        break;
      case 0x0006:
      case 0x0010:
        little_ = false, xcdr2_ = true;
        break;
      case 0x0007:
      case 0x0011:
        little_ = true, xcdr2_ = true;
        break;
      case 0x0008:
      case 0x0014:
        little_ = false, xcdr2_ = true, delimited_ = true;
        break;
      case 0x0009:
      case 0x0015:
        little_ = true, xcdr2_ = true, delimited_ = true;
        break;
      default:
        throw DecodeError("encapsulation " + encapsulation_name(id) +
                          " is not supported (only plain CDR: CDR_BE/LE, CDR2_BE/LE, D_CDR2_BE/LE)");
    }
    pos_ = 4;  // alignment counts from the first byte after the header
  }

  nlohmann::json root(const Type& t) {
    nlohmann::json j = value(t, t.name, 0);
    if (opt_.require_full) {
      const std::size_t end = n_;
      if (pos_ + 3 < end) {
        throw DecodeError(std::to_string(end - pos_) + " bytes remain after the end of '" + t.name + "'");
      }
    }
    return j;
  }

 private:
  [[noreturn]] void fail(const std::string& path, const std::string& msg) const {
    throw DecodeError(path + " (byte " + std::to_string(pos_) + "): " + msg);
  }
  void align(std::size_t a, const std::string& path) {
    if (xcdr2_ && a > 4) a = 4;
    const std::size_t body = pos_ - 4;
    const std::size_t pad = (a - body % a) % a;
    need(pad, path);
    pos_ += pad;
  }
  void need(std::size_t k, const std::string& path) const {
    if (k > n_ - pos_) {
      fail(path,
           "needs " + std::to_string(k) + " bytes, only " + std::to_string(n_ - pos_) + " remain (truncated payload?)");
    }
  }
  uint64_t raw(std::size_t k, const std::string& path) {
    align(k, path);
    need(k, path);
    uint64_t v = 0;
    if (little_) {
      for (std::size_t i = 0; i < k; ++i) v |= uint64_t{p_[pos_ + i]} << (8 * i);
    } else {
      for (std::size_t i = 0; i < k; ++i) v = (v << 8) | p_[pos_ + i];
    }
    pos_ += k;
    return v;
  }
  static nlohmann::json number(double d) {
    if (std::isnan(d)) return "nan";
    if (std::isinf(d)) return d > 0 ? "inf" : "-inf";
    return d;
  }

  nlohmann::json value(const Type& t, const std::string& path, int depth) {
    if (depth > kMaxDepth) fail(path, "types nest deeper than " + std::to_string(kMaxDepth) + " levels");
    switch (t.kind) {
      case Kind::Bool: {
        const uint64_t v = raw(1, path);
        if (v > 1) fail(path, "boolean holds " + std::to_string(v));
        return v == 1;
      }
      case Kind::Char:
        return std::string(1, static_cast<char>(raw(1, path)));
      case Kind::Octet:
      case Kind::UInt8:
        return raw(1, path);
      case Kind::Int8:
        return static_cast<int8_t>(raw(1, path));
      case Kind::Int16:
        return static_cast<int16_t>(raw(2, path));
      case Kind::UInt16:
        return static_cast<uint16_t>(raw(2, path));
      case Kind::Int32:
        return static_cast<int32_t>(raw(4, path));
      case Kind::UInt32:
        return static_cast<uint32_t>(raw(4, path));
      case Kind::Int64:
        return static_cast<int64_t>(raw(8, path));
      case Kind::UInt64:
        return raw(8, path);
      case Kind::Float32: {
        const auto bits = static_cast<uint32_t>(raw(4, path));
        float f;
        std::memcpy(&f, &bits, 4);
        return number(f);
      }
      case Kind::Float64: {
        const uint64_t bits = raw(8, path);
        double d;
        std::memcpy(&d, &bits, 8);
        return number(d);
      }
      case Kind::Enum: {
        const auto v = static_cast<uint32_t>(raw(4, path));
        const char* name = t.enumerator_name(v);
        if (!name) fail(path, "value " + std::to_string(v) + " is not an enumerator of " + t.name);
        if (opt_.enums_as_names) return name;
        return v;
      }
      case Kind::String: {
        const auto len = static_cast<uint32_t>(raw(4, path));
        if (len == 0) {
          if (xcdr2_) return "";
          fail(path, "string length 0 (XCDR1 strings include their terminating NUL)");
        }
        need(len, path);
        const char* s = reinterpret_cast<const char*>(p_ + pos_);
        const std::size_t chars = xcdr2_ && s[len - 1] != '\0' ? len : len - 1;
        if (!xcdr2_ && s[len - 1] != '\0') fail(path, "string is not NUL-terminated");
        if (t.bound && chars > t.bound) {
          fail(path, "string of " + std::to_string(chars) + " chars exceeds its bound " + std::to_string(t.bound));
        }
        pos_ += len;
        return std::string(s, chars);
      }
      case Kind::Sequence: {
        if (xcdr2_ && !idl::is_primitive(t.element->kind) && t.element->kind != Kind::Enum) raw(4, path);  // DHEADER
        const auto len = static_cast<uint32_t>(raw(4, path));
        if (t.bound && len > t.bound) {
          fail(path, "sequence of " + std::to_string(len) + " elements exceeds its bound " + std::to_string(t.bound));
        }
        // Each element takes at least one byte unless it is an empty struct (not allowed here).
        if (len > n_ - pos_)
          fail(path, "sequence claims " + std::to_string(len) + " elements, more than the payload holds");
        nlohmann::json a = nlohmann::json::array();
        for (uint32_t i = 0; i < len; ++i)
          a.push_back(value(*t.element, path + "[" + std::to_string(i) + "]", depth + 1));
        return a;
      }
      case Kind::Array: {
        if (xcdr2_ && !idl::is_primitive(t.element->kind) && t.element->kind != Kind::Enum) raw(4, path);  // DHEADER
        nlohmann::json a = nlohmann::json::array();
        for (uint64_t i = 0; i < t.bound; ++i)
          a.push_back(value(*t.element, path + "[" + std::to_string(i) + "]", depth + 1));
        return a;
      }
      case Kind::Struct: {
        if (!t.defined) fail(path, "struct '" + t.name + "' is only forward-declared in the schema");
        if (t.extensibility == idl::Extensibility::Mutable) {
          fail(path, "struct '" + t.name + "' is @mutable (parameter-list CDR), which is not supported");
        }
        std::size_t end = n_;
        if (xcdr2_ && t.extensibility == idl::Extensibility::Appendable) {
          const auto dheader = static_cast<uint32_t>(raw(4, path));
          if (dheader > n_ - pos_) fail(path, "DHEADER " + std::to_string(dheader) + " exceeds the payload");
          end = pos_ + dheader;
        }
        nlohmann::json o = nlohmann::json::object();
        for (const auto& f : t.fields) o[f.name] = value(*f.type, path + "." + f.name, depth + 1);
        if (end != n_) {
          if (pos_ > end) fail(path, "struct '" + t.name + "' is longer than its DHEADER says");
          pos_ = end;  // skip members appended by a newer writer
        }
        return o;
      }
    }
    fail(path, "unknown type kind");
  }

  const uint8_t* p_;
  std::size_t n_;
  const DecodeOptions& opt_;
  std::size_t pos_ = 0;
  bool little_ = true;
  bool xcdr2_ = false;
  bool delimited_ = false;
};

}  // namespace

nlohmann::json decode(const Type& root, const uint8_t* data, std::size_t size, const DecodeOptions& opt) {
  Decoder d(data, size, opt);
  return d.root(root);
}

}  // namespace talus::mcap::cdr
