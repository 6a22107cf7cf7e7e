#pragma once
// Loads a parameter struct from YAML through its field visitor: for_each_field(params, v) calls
// v("a.b.c", field&) for every leaf, or v("a.b.c", field&, min, max) for a leaf with bounds
// (talus_plant, talus_cable_plant, the laws provide one; units are in the key names). Keys
// present in the YAML overwrite the defaults; with `require_all` every field must be given.
// Unknown keys are caught by the root's finish(). Errors name file:line:column and the dotted
// key. Fields: bool, double, integers, std::string, enums (read through an ADL
// `bool parse(const char*, E&)`), std::array<double, N> (exactly N numbers) and
// std::vector<double> (a list); bounds apply to every number.
#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <type_traits>
#include <vector>

#include "talus/config.hpp"

namespace talus::config {

namespace detail {
template <typename T>
struct is_double_array : std::false_type {};
template <std::size_t N>
struct is_double_array<std::array<double, N>> : std::true_type {};

template <typename T, typename... B>
Range<T> range_of(const B&... bounds) {
  static_assert(sizeof...(B) == 0 || sizeof...(B) == 2, "bounds are given as min, max");
  if constexpr (sizeof...(B) == 2) {
    const double b[] = {static_cast<double>(bounds)...};
    return Range<T>{static_cast<T>(b[0]), static_cast<T>(b[1])};
  } else {
    return Range<T>{};
  }
}
}  // namespace detail

template <typename T, typename... B>
void load_field(const ConfigNode& root, const std::string& dotted, T& field, bool require_all, const B&... bounds) {
  ConfigNode node = root;
  std::string key = dotted;
  for (std::size_t dot; (dot = key.find('.')) != std::string::npos;) {
    const std::string head = key.substr(0, dot);
    if (!require_all && !node.has(head)) return;
    node = node.child(head);
    key = key.substr(dot + 1);
  }
  if (!require_all && !node.has(key)) return;
  if constexpr (std::is_enum_v<T>) {
    const std::string s = node.required<std::string>(key);
    if (!parse(s.c_str(), field)) node.fail(key, "'" + s + "' is not a valid value");
  } else if constexpr (detail::is_double_array<T>::value) {
    const auto v = node.required_list(key, field.size(), field.size(), detail::range_of<double>(bounds...));
    for (std::size_t i = 0; i < field.size(); ++i) field[i] = v[i];
  } else if constexpr (std::is_same_v<T, std::vector<double>>) {
    field = node.required_list(key, 0, std::numeric_limits<std::size_t>::max(), detail::range_of<double>(bounds...));
  } else if constexpr (std::is_same_v<T, bool> || std::is_same_v<T, std::string>) {
    field = node.required<T>(key);
  } else if constexpr (std::is_same_v<T, double>) {
    field = node.required<double>(key, detail::range_of<double>(bounds...));
  } else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>) {
    field = static_cast<T>(node.required<unsigned long>(key, detail::range_of<unsigned long>(bounds...)));
  } else {
    field = static_cast<T>(node.required<long>(key, detail::range_of<long>(bounds...)));
  }
}

template <typename P, typename ForEach>
void load_fields(const ConfigNode& root, P& params, ForEach&& for_each, bool require_all = false) {
  for_each(params, [&](const char* path, auto& field, const auto&... bounds) {
    load_field(root, path, field, require_all, bounds...);
  });
}

}  // namespace talus::config
