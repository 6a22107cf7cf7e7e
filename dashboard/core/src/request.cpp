#include "talus/dashboard/request.hpp"

#include <nlohmann/json.hpp>

#include <set>

namespace talus::dashboard {

const char* op_name(Op op) {
  switch (op) {
    case Op::Estop:
      return "estop";
    case Op::Login:
      return "login";
    case Op::Logout:
      return "logout";
    case Op::Arm:
      return "arm";
    case Op::Disarm:
      return "disarm";
    case Op::Reset:
      return "reset";
    case Op::SelectLaw:
      return "law";
    case Op::Ping:
      return "ping";
  }
  return "?";
}

bool needs_session(Op op) { return op == Op::Arm || op == Op::Disarm || op == Op::Reset || op == Op::SelectLaw; }

namespace {

struct OpSpec {
  Op op;
  std::set<std::string> required, optional;
};

const OpSpec* spec_of(const std::string& name) {
  static const OpSpec specs[] = {
      {Op::Estop, {}, {"reason", "token"}},
      {Op::Login, {"user", "password"}, {}},
      {Op::Logout, {"token"}, {}},
      {Op::Arm, {"token", "confirm"}, {"reason"}},
      {Op::Disarm, {"token"}, {"reason"}},
      {Op::Reset, {"token"}, {"reason"}},
      {Op::SelectLaw, {"token", "law", "device"}, {"reason"}},
      {Op::Ping, {}, {}},
  };
  for (const auto& s : specs) {
    if (name == op_name(s.op)) return &s;
  }
  return nullptr;
}

ParseResult fail(uint64_t id, std::string why) {
  ParseResult r;
  r.id = id;
  r.error = std::move(why);
  return r;
}

}  // namespace

ParseResult parse_request(std::string_view text, std::size_t max_bytes) {
  if (text.size() > max_bytes)
    return fail(0, "message of " + std::to_string(text.size()) + " bytes exceeds " + std::to_string(max_bytes));
  const nlohmann::json j = nlohmann::json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded()) return fail(0, "not JSON");
  if (!j.is_object()) return fail(0, "expected a JSON object");
  uint64_t id = 0;
  if (auto it = j.find("id"); it != j.end()) {
    if (!it->is_number_unsigned() || it->get<uint64_t>() > (1ULL << 53))
      return fail(0, "'id' must be an integer 0..2^53");
    id = it->get<uint64_t>();
  }
  const auto op_it = j.find("op");
  if (op_it == j.end() || !op_it->is_string()) return fail(id, "missing 'op'");
  const std::string op = op_it->get<std::string>();
  const OpSpec* spec = spec_of(op);
  if (!spec) return fail(id, "unknown op '" + op.substr(0, 32) + "'");
  ClientRequest r;
  r.op = spec->op;
  r.id = id;
  for (const auto& [key, value] : j.items()) {
    if (key == "op" || key == "id") continue;
    if (!spec->required.count(key) && !spec->optional.count(key))
      return fail(id, "op '" + op + "' has no field '" + key.substr(0, 32) + "'");
    if (key == "confirm") {
      if (!value.is_boolean()) return fail(id, "'confirm' must be true or false");
      r.confirm = value.get<bool>();
      continue;
    }
    if (!value.is_string()) return fail(id, "'" + key + "' must be a string");
    const std::string s = value.get<std::string>();
    std::size_t max_len = 128;
    if (key == "token") max_len = 128;
    if (key == "user") max_len = 32;
    if (key == "password") max_len = 256;
    if (key == "law" || key == "device") max_len = 32;
    if (s.size() > max_len) return fail(id, "'" + key + "' is longer than " + std::to_string(max_len) + " characters");
    for (unsigned char c : s) {
      if (c < 0x20 && key != "password") return fail(id, "'" + key + "' has a control character");
    }
    if (key == "token") r.token = s;
    else if (key == "user") r.user = s;
    else if (key == "password") r.password = s;
    else if (key == "reason") r.reason = s;
    else if (key == "law") r.law = s;
    else if (key == "device") r.device = s;
  }
  for (const auto& k : spec->required) {
    if (!j.contains(k)) return fail(id, "op '" + op + "' needs '" + k + "'");
  }
  if (r.op == Op::Arm && !r.confirm) return fail(id, "arming needs the operator's confirmation (confirm: true)");
  if (r.op == Op::SelectLaw) {
    static const std::set<std::string> laws = {"none", "adaptive_backstepping", "pid", "switched_cable"};
    if (!laws.count(r.law))
      return fail(id, "unknown law '" + r.law + "' (none, adaptive_backstepping, pid, switched_cable)");
    if (r.device != "left" && r.device != "right") return fail(id, "unknown device '" + r.device + "' (left, right)");
  }
  ParseResult out;
  out.id = id;
  out.request = std::move(r);
  return out;
}

}  // namespace talus::dashboard
