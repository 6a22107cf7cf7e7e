#pragma once
// What a page may ask over its WebSocket, parsed and checked before anything acts on it.
// Every message is one JSON object {"op": "...", "id": N, ...} of at most `max_bytes`; unknown
// ops, unknown or mistyped fields, over-long strings are refused with a reason. Pure.
//
//   op        fields                         needs a session
//   estop     reason?                        no (never refused here)
//   login     user, password                 no
//   logout    token                          no
//   arm       token, reason?, confirm:true   yes (confirm: the page asked "really arm?")
//   disarm    token, reason?                 yes
//   reset     token, reason?                 yes
//   law       token, law, device             yes  (OPERATOR_SELECT_LAW)
//   ping      -                              no
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace talus::dashboard {

enum class Op { Estop, Login, Logout, Arm, Disarm, Reset, SelectLaw, Ping };

const char* op_name(Op op);
// True for the ops that change what the orthosis may do (they need a logged-in operator).
bool needs_session(Op op);

struct ClientRequest {
  Op op = Op::Ping;
  uint64_t id = 0;    // the page's own number, echoed in the answer
  std::string token;  // session token
  std::string user, password;
  std::string reason;    // <= 128 characters (OperatorRequest.reason)
  bool confirm = false;  // arm: the operator confirmed
  std::string law;       // adaptive_backstepping | pid | switched_cable | none
  std::string device;    // left | right
};

struct ParseResult {
  std::optional<ClientRequest> request;
  uint64_t id = 0;    // best effort, for the error answer
  std::string error;  // empty when request is set
};

ParseResult parse_request(std::string_view text, std::size_t max_bytes = 4096);

}  // namespace talus::dashboard
