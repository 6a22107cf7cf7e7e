#include "talus/security_policy.hpp"

#include "talus/topics.hpp"

namespace talus::security {

std::vector<Grant> grants(const std::vector<DeviceConfig>& devices) {
  const std::string status = topics::safety_status().name, event = topics::safety_event().name,
                    request = topics::operator_request().name, response = topics::operator_response().name,
                    heartbeat = topics::heartbeat().name;
  // The recorder's and dashboard's view: every topic of every device there can be (they
  // subscribe to both sides so a device that appears later is recorded; talus-record, the
  // dashboard), not only this rig's: reading is all they may do with it.
  std::vector<std::string> every;
  for (const auto& t : topics::all({msg::DEVICE_LEFT, msg::DEVICE_RIGHT})) every.push_back(t.name);
  std::vector<Grant> out;
  std::vector<std::string> all_samples, all_commands, all_states;
  for (const auto& d : devices) {
    const std::string sample = topics::sensor_sample(d.id).name, command = topics::actuator_command(d.id).name,
                      state = topics::controller_state(d.id).name;
    all_samples.push_back(sample);
    all_commands.push_back(command);
    all_states.push_back(state);
    // hardware_bridge/app/main.cpp: samples and its heartbeat out; its commands and the status in,
    // and the heartbeats (at start-up it refuses to run beside another bridge of its device).
    out.push_back({"bridge-" + d.name, {sample, heartbeat}, {command, status, heartbeat}});
    // controller/app/main.cpp: commands, state, heartbeat out; its samples, status, requests (SELECT_LAW)
    // and the supervisor's answers (a law changes only once the supervisor accepted it) in.
    out.push_back({"controller-" + d.name, {command, state, heartbeat}, {sample, status, request, response}});
  }
  // supervisor/app/node.cpp: status_watch reads safety/status to see other writers of it.
  Grant sup{"supervisor", {status, event, response, heartbeat}, {}};
  sup.subscribe.insert(sup.subscribe.end(), all_samples.begin(), all_samples.end());
  sup.subscribe.insert(sup.subscribe.end(), all_commands.begin(), all_commands.end());
  sup.subscribe.insert(sup.subscribe.end(), {heartbeat, request, status});
  out.push_back(sup);
  // The recorder writes nothing but its own heartbeat (the supervisor checks the recorder's health).
  out.push_back({"recorder", {heartbeat}, every});
  out.push_back({"dashboard", {request, heartbeat}, every});
  // talus-launch, talus-arm/-disarm/-reset/-estop, talus-status.
  Grant op{"operator", {request}, {response, status, heartbeat}};
  op.subscribe.insert(op.subscribe.end(), all_samples.begin(), all_samples.end());
  op.subscribe.insert(op.subscribe.end(), all_states.begin(), all_states.end());
  out.push_back(op);
  return out;
}

std::string identity_for_participant(const std::string& name) {
  for (const char* side : {"left", "right"}) {
    if (name == std::string("talus-bridge-") + side) return std::string("bridge-") + side;
    if (name == std::string("talus-controller-") + side) return std::string("controller-") + side;
  }
  if (name == "talus-supervisor") return "supervisor";
  if (name == "talus-record") return "recorder";
  if (name == "talus-dashboard") return "dashboard";
  for (const char* tool : {"talus-launch", "talus-arm", "talus-disarm", "talus-reset", "talus-estop", "talus-status"}) {
    if (name == tool) return "operator";
  }
  return {};
}

Files files_of(const std::string& dir, const std::string& identity) {
  const std::string id = dir + "/" + identity + "/";
  return {dir + "/identity_ca.pem", dir + "/permissions_ca.pem", dir + "/governance.p7s", id + "cert.pem",
          id + "key.pem",           id + "permissions.p7s"};
}

std::string subject_of(const std::string& identity) { return "CN=" + identity + ",O=Talus Lab"; }
std::string subj_arg_of(const std::string& identity) { return "/O=Talus Lab/CN=" + identity; }

}  // namespace talus::security
