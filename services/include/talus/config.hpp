#pragma once
// Typed, validated YAML configuration.
//
// Every process reads its YAML through ConfigNode before it touches DDS or hardware.
// Each accessor names the key it expects; finish() rejects every key nobody asked for.
// Errors carry file, line, column and the dotted key path, e.g.
//   config/bridge.yaml:7:3: bridge.watchdog_ms: 0 is out of range [1, 1000]

#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

namespace talus::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

template <typename T>
struct Range {
  T min = std::numeric_limits<T>::lowest();
  T max = std::numeric_limits<T>::max();
};

// A view of one YAML mapping with its location, for typed, checked reads.
class ConfigNode {
 public:
  ConfigNode(YAML::Node node, std::string file, std::string path);
  ConfigNode(const ConfigNode&) = default;
  // Rebinds the view. (YAML::Node's own operator= would overwrite the referenced YAML value.)
  ConfigNode& operator=(const ConfigNode& other);

  // Loads `file`; a missing file, a YAML syntax error or a non-mapping root is a ConfigError.
  static ConfigNode load_file(const std::string& file);
  static ConfigNode load_string(const std::string& text, const std::string& name);

  bool has(const std::string& key) const;

  template <typename T>
  T required(const std::string& key, Range<T> range = {}) const;
  template <typename T>
  T optional(const std::string& key, T fallback, Range<T> range = {}) const;

  // One of `choices` (e.g. backend names); anything else lists the valid ones.
  std::string required_choice(const std::string& key, const std::vector<std::string>& choices) const;
  std::string optional_choice(const std::string& key, const std::string& fallback,
                              const std::vector<std::string>& choices) const;

  // Fixed-length or bounded lists of numbers.
  std::vector<double> required_list(const std::string& key, std::size_t min_len, std::size_t max_len,
                                    Range<double> range = {}) const;

  // A list of non-empty strings; `check` may throw std::invalid_argument for an item, which
  // becomes an error naming that item's file:line.
  std::vector<std::string> required_string_list(const std::string& key, std::size_t min_len, std::size_t max_len,
                                                const std::function<void(const std::string&)>& check = {}) const;

  ConfigNode child(const std::string& key) const;  // required mapping
  std::optional<ConfigNode> optional_child(const std::string& key) const;
  std::vector<ConfigNode> child_list(const std::string& key) const;  // list of mappings

  // Reject keys that no accessor asked for, here and in every child view handed out.
  // Call once on the root after reading everything.
  void finish() const;

  const std::string& file() const { return file_; }
  const std::string& path() const { return path_; }
  // "file:line:col: path" for messages about this node or one of its keys.
  std::string where(const std::string& key = {}) const;
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

  const YAML::Node& yaml() const { return node_; }

 private:
  YAML::Node value_node(const std::string& key) const;
  std::string key_path(const std::string& key) const;
  std::string location_of(const std::string& key) const;

  YAML::Node node_;
  std::string file_;
  std::string path_;
  // Keys asked for and child views handed out, shared by copies of this view, so
  // finish() on the root checks the whole tree.
  struct Tracker {
    std::set<std::string> asked;
    std::vector<ConfigNode> children;
  };
  std::shared_ptr<Tracker> tracker_;
};

// Parses a scalar as T with a message naming the expected type.
template <typename T>
T parse_scalar(const ConfigNode& parent, const std::string& key, const YAML::Node& value);

}  // namespace talus::config
