#include "manifest.hpp"

#include <set>

#include "talus/config.hpp"

namespace talus::launch {

Manifest load_manifest(const std::string& file) {
  using config::ConfigNode;
  const ConfigNode root = ConfigNode::load_file(file);
  Manifest m;
  m.file = file;
  m.name = root.required<std::string>("name");
  std::set<std::string> names;
  for (const auto& p : root.child_list("processes")) {
    ProcessSpec s;
    s.name = p.required<std::string>("name");
    if (!names.insert(s.name).second) p.fail("name", "process '" + s.name + "' is listed twice");
    s.program = p.required<std::string>("program");
    if (s.program.rfind("talus-", 0) != 0 || s.program.find('/') != std::string::npos) {
      p.fail("program", "'" + s.program + "' is not a Talus program name (talus-<tool>)");
    }
    if (p.has("args")) {
      const YAML::Node a = p.yaml()["args"];
      if (!a.IsSequence()) p.fail("args", "expected a list of strings");
      for (const auto& x : a) {
        if (!x.IsScalar()) p.fail("args", "expected a list of strings");
        s.args.push_back(x.Scalar());
      }
    }
    s.optional = p.optional<bool>("optional", false);
    s.record = p.optional<bool>("record", false);
    m.processes.push_back(s);
  }
  if (root.has("require_heartbeats")) {
    const YAML::Node a = root.yaml()["require_heartbeats"];
    if (!a.IsSequence()) root.fail("require_heartbeats", "expected a list");
    for (const auto& x : a) {
      const std::string r = x.Scalar();
      if (r != "bridge" && r != "controller" && r != "supervisor" && r != "recorder") {
        root.fail("require_heartbeats", "'" + r + "' is not one of: bridge, controller, supervisor, recorder");
      }
      m.require_heartbeats.push_back(r);
    }
  }
  m.arm = root.optional<bool>("arm", false);
  if (root.has("security")) m.security = root.required<bool>("security");
  root.finish();
  return m;
}

}  // namespace talus::launch
