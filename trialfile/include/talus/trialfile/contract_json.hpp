#pragma once
// A contract type (talus/contracts.hpp) <-> the JSON shape cdr::decode gives a message of its
// schema (enums as numbers, NaN/inf as "nan"/"inf"/"-inf"), by the types' generated field walk
// (for_each_field): members are matched by name, so a recording whose schema is older or newer
// than the build's decodes member by member; members the JSON lacks keep their value.
//
//   nlohmann::json j = cdr::decode(type, data, size, {/*enums_as_names=*/false});
//   msg::SensorSample s;
//   trialfile::from_json(j, s);   // std::invalid_argument naming the member on a type mismatch
#include <array>
#include <cmath>
#include <cstddef>
#include <limits>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

namespace talus::trialfile {

namespace detail {

struct ProbeVisitor {
  template <class F>
  void operator()(const char*, F&) const {}
};
template <class T, class = void>
struct has_fields : std::false_type {};
template <class T>
struct has_fields<T, std::void_t<decltype(std::declval<T&>().for_each_field(ProbeVisitor{}))>> : std::true_type {};

template <class T>
struct is_vector : std::false_type {};
template <class T, class A>
struct is_vector<std::vector<T, A>> : std::true_type {};
template <class T>
struct is_array : std::false_type {};
template <class T, std::size_t N>
struct is_array<std::array<T, N>> : std::true_type {};
// A bounded string member (msg::FixedString<N>): text with a compile-time capacity.
template <class T, class = void>
struct is_fixed_string : std::false_type {};
template <class T>
struct is_fixed_string<T, std::void_t<decltype(T::max_size), decltype(std::declval<const T&>().to_string())>>
    : std::true_type {};

[[noreturn]] inline void mismatch(const std::string& path, const nlohmann::json& j, const char* want) {
  throw std::invalid_argument(path + ": " + j.dump() + " is not " + want);
}

template <class T>
nlohmann::json to_json_value(const T& v) {
  if constexpr (has_fields<T>::value) {
    nlohmann::json o = nlohmann::json::object();
    v.for_each_field([&](const char* name, const auto& f) { o[name] = to_json_value(f); });
    return o;
  } else if constexpr (is_vector<T>::value || is_array<T>::value) {
    nlohmann::json a = nlohmann::json::array();
    for (const auto& e : v) a.push_back(to_json_value(e));
    return a;
  } else if constexpr (is_fixed_string<T>::value) {
    return v.to_string();
  } else if constexpr (std::is_same_v<T, std::string> || std::is_same_v<T, bool>) {
    return v;
  } else if constexpr (std::is_enum_v<T>) {
    return static_cast<uint64_t>(v);
  } else if constexpr (std::is_floating_point_v<T>) {
    if (std::isnan(v)) return "nan";
    if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
    return static_cast<double>(v);
  } else if constexpr (std::is_same_v<T, char>) {
    return std::string(1, v);
  } else {
    static_assert(std::is_integral_v<T>, "a contract member of an unexpected type");
    return v;
  }
}

template <class T>
void from_json_value(const nlohmann::json& j, T& v, const std::string& path) {
  if constexpr (has_fields<T>::value) {
    if (!j.is_object()) mismatch(path, j, "an object");
    v.for_each_field([&](const char* name, auto& f) {
      const auto it = j.find(name);
      if (it != j.end()) from_json_value(*it, f, path.empty() ? std::string(name) : path + "." + name);
    });
  } else if constexpr (is_vector<T>::value || is_array<T>::value) {
    if (!j.is_array()) mismatch(path, j, "an array");
    if constexpr (is_vector<T>::value) {
      v.resize(j.size());
    } else if (j.size() != v.size()) {
      mismatch(path, j, ("an array of " + std::to_string(v.size())).c_str());
    }
    for (std::size_t i = 0; i < v.size(); ++i) from_json_value(j[i], v[i], path + "[" + std::to_string(i) + "]");
  } else if constexpr (is_fixed_string<T>::value || std::is_same_v<T, std::string>) {
    if (!j.is_string()) mismatch(path, j, "a string");
    v = j.get<std::string>();
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!j.is_boolean()) mismatch(path, j, "a boolean");
    v = j.get<bool>();
  } else if constexpr (std::is_floating_point_v<T>) {
    if (j.is_number()) {
      v = static_cast<T>(j.get<double>());
    } else if (j.is_string() && (j == "nan" || j == "inf" || j == "-inf")) {
      const auto s = j.get<std::string>();
      v = s == "nan" ? std::numeric_limits<T>::quiet_NaN()
                     : (s == "inf" ? std::numeric_limits<T>::infinity() : -std::numeric_limits<T>::infinity());
    } else {
      mismatch(path, j, "a number");
    }
  } else if constexpr (std::is_same_v<T, char>) {
    if (!j.is_string() || j.get<std::string>().size() != 1) mismatch(path, j, "one character");
    v = j.get<std::string>()[0];
  } else {
    using I = std::conditional_t<std::is_enum_v<T>, std::underlying_type<T>, std::common_type<T>>;
    using N = typename I::type;
    if (!j.is_number_integer()) mismatch(path, j, "an integer");
    const bool fits =
        std::is_signed_v<N>
            ? (j.is_number_unsigned() ? j.get<uint64_t>() <= static_cast<uint64_t>(std::numeric_limits<N>::max())
                                      : j.get<int64_t>() >= static_cast<int64_t>(std::numeric_limits<N>::min()) &&
                                            j.get<int64_t>() <= static_cast<int64_t>(std::numeric_limits<N>::max()))
            : (j.is_number_unsigned() || j.get<int64_t>() >= 0) &&
                  j.get<uint64_t>() <= static_cast<uint64_t>(std::numeric_limits<N>::max());
    if (!fits) mismatch(path, j, "in the member's range");
    v = static_cast<T>(std::is_signed_v<N> ? static_cast<N>(j.get<int64_t>()) : static_cast<N>(j.get<uint64_t>()));
  }
}

}  // namespace detail

template <class T>
nlohmann::json to_json(const T& message) {
  return detail::to_json_value(message);
}

template <class T>
void from_json(const nlohmann::json& j, T& message) {
  detail::from_json_value(j, message, "");
}

}  // namespace talus::trialfile
