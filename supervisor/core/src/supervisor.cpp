#include "talus/safety/supervisor.hpp"

#include <cstdio>

#include "talus/safety/names.hpp"

namespace talus::safety {

Supervisor::Supervisor(const SupervisorParams& p) : mon_(p) {}

void Supervisor::evaluate(int64_t now_ns, int64_t real_ns, TransitionList& out) {
  out.clear();
  mon_.evaluate(now_ns, real_ns, conditions_, warnings_);
  prearm_ = mon_.prearm(now_ns, conditions_);
  last_eval_ns_ = now_ns;
  while (out.size < out.items.size() && StateMachine::on_conditions(m_, conditions_, out.items[out.size])) ++out.size;
}

Decision Supervisor::decide(const OperatorInput& in, int64_t now_ns, int64_t real_ns) const {
  const Permission pre{prearm_.ok, prearm_.first_failure.data()};
  static thread_local char why[128];
  Permission clear{true, ""};
  for (const auto& t : m_.latched) {
    if (!mon_.cleared(t, now_ns, conditions_, why, sizeof(why))) {
      clear = Permission{false, why};
      break;
    }
  }
  return StateMachine::decide(m_, in, pre, clear, real_ns, mon_.params().timing.max_request_age_ns);
}

void Supervisor::state_reason(char* buf, std::size_t n) const {
  switch (m_.state) {
    case msg::SAFETY_STATE_BOOT:
      std::snprintf(buf, n, "starting");
      return;
    case msg::SAFETY_STATE_ARMED:
      if (!warnings_.empty())
        std::snprintf(buf, n, "armed by %s; warning: %s", m_.armed_by.data(), warnings_[0].detail.data());
      else std::snprintf(buf, n, "armed by %s", m_.armed_by.data());
      return;
    case msg::SAFETY_STATE_DISARMED:
      if (prearm_.ok) std::snprintf(buf, n, "ready to arm");
      else std::snprintf(buf, n, "pre-arm: %s", prearm_.first_failure.data());
      return;
    case msg::SAFETY_STATE_TRIPPED:
    case msg::SAFETY_STATE_ESTOPPED:
      if (m_.latched.empty()) std::snprintf(buf, n, "%s", state_name(m_.state));
      else std::snprintf(buf, n, "%s: %s", reason_name(m_.latched[0].reason), m_.latched[0].detail.data());
      return;
  }
}

}  // namespace talus::safety
