#include "talus/config.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <type_traits>

namespace talus::config {
namespace {

std::string mark_text(const YAML::Mark& m) {
  if (m.line < 0) return "";
  return std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

std::string scalar_text(const YAML::Node& n) {
  if (n.IsScalar()) return "'" + n.Scalar() + "'";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a mapping";
  return "nothing";
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1)});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

// Duplicate keys are almost always a copy-paste mistake; yaml-cpp keeps both silently.
void reject_duplicates(const YAML::Node& n, const std::string& file, const std::string& path) {
  if (n.IsMap()) {
    std::set<std::string> seen;
    for (const auto& kv : n) {
      const std::string key = kv.first.Scalar();
      const std::string here = path.empty() ? key : path + "." + key;
      if (!seen.insert(key).second) {
        throw ConfigError(file + ":" + mark_text(kv.first.Mark()) + ": " + here + ": duplicate key");
      }
      reject_duplicates(kv.second, file, here);
    }
  } else if (n.IsSequence()) {
    std::size_t i = 0;
    for (const auto& item : n) reject_duplicates(item, file, path + "[" + std::to_string(i++) + "]");
  }
}

ConfigNode from_root(YAML::Node root, const std::string& file) {
  if (!root.IsDefined() || root.IsNull()) {
    throw ConfigError(file + ": the file is empty; expected a YAML mapping");
  }
  if (!root.IsMap()) {
    throw ConfigError(file + ":" + mark_text(root.Mark()) + ": expected a YAML mapping at the top level, got " +
                      scalar_text(root));
  }
  reject_duplicates(root, file, "");
  return ConfigNode(root, file, "");
}

template <typename T>
constexpr const char* type_name() {
  if constexpr (std::is_same_v<T, bool>) return "a boolean (true/false)";
  else if constexpr (std::is_integral_v<T> && std::is_unsigned_v<T>) return "a non-negative integer";
  else if constexpr (std::is_integral_v<T>) return "an integer";
  else if constexpr (std::is_floating_point_v<T>) return "a number";
  else return "a string";
}

template <typename T>
std::string show(const T& v) {
  if constexpr (std::is_same_v<T, std::string>) {
    return "'" + v + "'";
  } else if constexpr (std::is_same_v<T, bool>) {
    return v ? "true" : "false";
  } else {
    std::ostringstream os;
    os << v;
    return os.str();
  }
}

}  // namespace

ConfigNode::ConfigNode(YAML::Node node, std::string file, std::string path)
    : node_(node), file_(std::move(file)), path_(std::move(path)), tracker_(std::make_shared<Tracker>()) {}

ConfigNode& ConfigNode::operator=(const ConfigNode& other) {
  if (this != &other) {
    node_.reset(other.node_);
    file_ = other.file_;
    path_ = other.path_;
    tracker_ = other.tracker_;
  }
  return *this;
}

ConfigNode ConfigNode::load_file(const std::string& file) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file + ": cannot open configuration file");
  std::stringstream buf;
  buf << in.rdbuf();
  return load_string(buf.str(), file);
}

ConfigNode ConfigNode::load_string(const std::string& text, const std::string& name) {
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw ConfigError(name + ":" + mark_text(e.mark) + ": YAML syntax error: " + e.msg);
  }
  return from_root(root, name);
}

std::string ConfigNode::key_path(const std::string& key) const {
  if (key.empty()) return path_.empty() ? "(top level)" : path_;
  return path_.empty() ? key : path_ + "." + key;
}

std::string ConfigNode::location_of(const std::string& key) const {
  if (!key.empty()) {
    for (const auto& kv : node_) {
      if (kv.first.Scalar() == key) {
        const auto m = kv.second.IsNull() ? kv.first.Mark() : kv.second.Mark();
        return mark_text(m);
      }
    }
  }
  return mark_text(node_.Mark());
}

std::string ConfigNode::where(const std::string& key) const {
  const std::string loc = location_of(key);
  return file_ + (loc.empty() ? "" : ":" + loc) + ": " + key_path(key);
}

void ConfigNode::fail(const std::string& key, const std::string& message) const {
  throw ConfigError(where(key) + ": " + message);
}

bool ConfigNode::has(const std::string& key) const {
  tracker_->asked.insert(key);
  return node_[key].IsDefined();
}

YAML::Node ConfigNode::value_node(const std::string& key) const {
  tracker_->asked.insert(key);
  const YAML::Node v = node_[key];
  if (!v.IsDefined()) fail("", "missing required key '" + key + "'");
  if (v.IsNull()) fail(key, "has no value");
  return v;
}

template <typename T>
T parse_scalar(const ConfigNode& parent, const std::string& key, const YAML::Node& value) {
  if (!value.IsScalar()) parent.fail(key, std::string("expected ") + type_name<T>() + ", got " + scalar_text(value));
  if constexpr (std::is_same_v<T, std::string>) {
    return value.Scalar();
  } else if constexpr (std::is_same_v<T, bool>) {
    const std::string& s = value.Scalar();
    if (s == "true") return true;
    if (s == "false") return false;
    parent.fail(key, std::string("expected ") + type_name<T>() + ", got '" + s + "'");
  } else if constexpr (std::is_integral_v<T>) {
    long long v = 0;
    try {
      v = value.as<long long>();
    } catch (const YAML::Exception&) {
      parent.fail(key, std::string("expected ") + type_name<T>() + ", got '" + value.Scalar() + "'");
    }
    if (v < static_cast<long long>(std::numeric_limits<T>::min()) ||
        (v > 0 &&
         static_cast<unsigned long long>(v) > static_cast<unsigned long long>(std::numeric_limits<T>::max()))) {
      parent.fail(key, std::string("expected ") + type_name<T>() + ", got '" + value.Scalar() + "'");
    }
    return static_cast<T>(v);
  } else {
    double v = 0;
    try {
      v = value.as<double>();
    } catch (const YAML::Exception&) {
      parent.fail(key, std::string("expected ") + type_name<T>() + ", got '" + value.Scalar() + "'");
    }
    if (!std::isfinite(v)) parent.fail(key, "expected a finite number, got '" + value.Scalar() + "'");
    return static_cast<T>(v);
  }
}

template <typename T>
static void check_range(const ConfigNode& n, const std::string& key, const T& v, const Range<T>& r) {
  if constexpr (!std::is_same_v<T, std::string> && !std::is_same_v<T, bool>) {
    if (v < r.min || v > r.max) {
      n.fail(key, show(v) + " is out of range [" + show(r.min) + ", " + show(r.max) + "]");
    }
  }
}

template <typename T>
T ConfigNode::required(const std::string& key, Range<T> range) const {
  T v = parse_scalar<T>(*this, key, value_node(key));
  check_range(*this, key, v, range);
  return v;
}

template <typename T>
T ConfigNode::optional(const std::string& key, T fallback, Range<T> range) const {
  tracker_->asked.insert(key);
  if (!node_[key].IsDefined()) return fallback;
  return required<T>(key, range);
}

std::string ConfigNode::required_choice(const std::string& key, const std::vector<std::string>& choices) const {
  std::string v = required<std::string>(key);
  if (std::find(choices.begin(), choices.end(), v) == choices.end()) {
    std::string list;
    for (const auto& c : choices) list += (list.empty() ? "" : ", ") + c;
    fail(key, "'" + v + "' is not one of: " + list);
  }
  return v;
}

std::string ConfigNode::optional_choice(const std::string& key, const std::string& fallback,
                                        const std::vector<std::string>& choices) const {
  tracker_->asked.insert(key);
  if (!node_[key].IsDefined()) return fallback;
  return required_choice(key, choices);
}

std::vector<double> ConfigNode::required_list(const std::string& key, std::size_t min_len, std::size_t max_len,
                                              Range<double> range) const {
  const YAML::Node v = value_node(key);
  if (!v.IsSequence()) fail(key, "expected a list of numbers, got " + scalar_text(v));
  if (v.size() < min_len || v.size() > max_len) {
    fail(key, "expected " +
                  (min_len == max_len ? std::to_string(min_len)
                                      : std::to_string(min_len) + " to " + std::to_string(max_len)) +
                  " numbers, got " + std::to_string(v.size()));
  }
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string item = key + "[" + std::to_string(i) + "]";
    ConfigNode holder(node_, file_, path_);  // messages point at the list
    double d = 0;
    if (!v[i].IsScalar()) fail(key, "item " + std::to_string(i) + ": expected a number, got " + scalar_text(v[i]));
    try {
      d = v[i].as<double>();
    } catch (const YAML::Exception&) {
      throw ConfigError(file_ + ":" + mark_text(v[i].Mark()) + ": " + key_path(item) + ": expected a number, got '" +
                        v[i].Scalar() + "'");
    }
    if (!std::isfinite(d) || d < range.min || d > range.max) {
      throw ConfigError(file_ + ":" + mark_text(v[i].Mark()) + ": " + key_path(item) + ": " + show(d) +
                        " is out of range [" + show(range.min) + ", " + show(range.max) + "]");
    }
    out.push_back(d);
  }
  return out;
}

std::vector<std::string> ConfigNode::required_string_list(const std::string& key, std::size_t min_len,
                                                          std::size_t max_len,
                                                          const std::function<void(const std::string&)>& check) const {
  const YAML::Node v = value_node(key);
  if (!v.IsSequence()) fail(key, "expected a list of strings, got " + scalar_text(v));
  if (v.size() < min_len || v.size() > max_len) {
    fail(key, "expected " +
                  (min_len == max_len ? std::to_string(min_len)
                                      : std::to_string(min_len) + " to " + std::to_string(max_len)) +
                  " entries, got " + std::to_string(v.size()));
  }
  std::vector<std::string> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string item = key + "[" + std::to_string(i) + "]";
    if (!v[i].IsScalar() || v[i].Scalar().empty()) {
      throw ConfigError(file_ + ":" + mark_text(v[i].Mark()) + ": " + key_path(item) + ": expected a non-empty string");
    }
    if (check) {
      try {
        check(v[i].Scalar());
      } catch (const std::invalid_argument& e) {
        throw ConfigError(file_ + ":" + mark_text(v[i].Mark()) + ": " + key_path(item) + ": " + e.what());
      }
    }
    out.push_back(v[i].Scalar());
  }
  return out;
}

ConfigNode ConfigNode::child(const std::string& key) const {
  const YAML::Node v = value_node(key);
  if (!v.IsMap()) fail(key, "expected a mapping, got " + scalar_text(v));
  // Asking twice for the same mapping gives the same view, so the keys read through
  // either count for finish().
  for (const auto& existing : tracker_->children) {
    if (existing.path() == key_path(key)) return existing;
  }
  ConfigNode c(v, file_, key_path(key));
  tracker_->children.push_back(c);
  return c;
}

std::optional<ConfigNode> ConfigNode::optional_child(const std::string& key) const {
  tracker_->asked.insert(key);
  if (!node_[key].IsDefined()) return std::nullopt;
  return child(key);
}

std::vector<ConfigNode> ConfigNode::child_list(const std::string& key) const {
  const YAML::Node v = value_node(key);
  if (!v.IsSequence()) fail(key, "expected a list, got " + scalar_text(v));
  std::vector<ConfigNode> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const std::string item = key_path(key) + "[" + std::to_string(i) + "]";
    if (!v[i].IsMap()) {
      throw ConfigError(file_ + ":" + mark_text(v[i].Mark()) + ": " + item + ": expected a mapping, got " +
                        scalar_text(v[i]));
    }
    ConfigNode c(v[i], file_, item);
    tracker_->children.push_back(c);
    out.push_back(c);
  }
  return out;
}

void ConfigNode::finish() const {
  for (const auto& kv : node_) {
    const std::string key = kv.first.Scalar();
    if (tracker_->asked.count(key)) continue;
    std::string hint;
    std::size_t best = 3;
    for (const auto& known : tracker_->asked) {
      const std::size_t d = edit_distance(key, known);
      if (d < best) {
        best = d;
        hint = " (did you mean '" + known + "'?)";
      }
    }
    throw ConfigError(file_ + ":" + mark_text(kv.first.Mark()) + ": " + key_path(key) + ": unknown key" + hint);
  }
  for (const auto& c : tracker_->children) c.finish();
}

#define TALUS_CONFIG_INSTANTIATE(T)                                          \
  template T ConfigNode::required<T>(const std::string&, Range<T>) const;    \
  template T ConfigNode::optional<T>(const std::string&, T, Range<T>) const; \
  template T parse_scalar<T>(const ConfigNode&, const std::string&, const YAML::Node&);

TALUS_CONFIG_INSTANTIATE(bool)
TALUS_CONFIG_INSTANTIATE(int)
TALUS_CONFIG_INSTANTIATE(unsigned)
TALUS_CONFIG_INSTANTIATE(long)
TALUS_CONFIG_INSTANTIATE(unsigned long)
TALUS_CONFIG_INSTANTIATE(double)
TALUS_CONFIG_INSTANTIATE(std::string)

}  // namespace talus::config
