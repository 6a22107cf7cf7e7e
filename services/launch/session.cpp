#include "session.hpp"

#include <cmath>
#include <cstdio>

#include "talus/enum_names.hpp"

namespace talus::launch {

// ---------------------------------------------------------------- TrackingStats

double TrackingStats::Quantity::rms() const { return n ? std::sqrt(sum_sq / static_cast<double>(n)) * scale : NAN; }

void TrackingStats::on_state(const msg::ControllerState& s, bool armed) {
  strides_ = s.stride_count();
  seen_ = true;
  if (s.law() == msg::LAW_SWITCHED_CABLE) cable_ = true;
  if (s.mode() == msg::MODE_FAULT && !fault_) {
    fault_ = true;
    fault_text_ = s.fault_reason().to_string();
  }
  if (!armed || s.mode() != msg::MODE_TRACKING || !std::isfinite(s.error())) return;
  const int k = static_cast<int>(s.tracked());
  if (k < 0 || k >= static_cast<int>(q_.size())) return;
  const msg::SubLaw sub_law = s.active_sublaw();
  const int sub = static_cast<int>(sub_law);
  if (sub >= 0 && sub < static_cast<int>(sublaw_.size())) ++sublaw_[static_cast<std::size_t>(sub)];
  if (s.tracked() == msg::TRACKED_CABLE_TENSION_N) {
    const bool slack = s.measured() < kSlackTensionN;
    if (slack && !slack_) ++slack_events_;
    slack_ = slack;
    if (slack && sub_law == msg::SUBLAW_TENSIONING) ++slack_tensioning_;
    // The tension error is the tensioning law's (against T_d); the swing follower holds a low
    // pretension and is not what the issue's +-20 % is about.
    if (sub_law != msg::SUBLAW_TENSIONING) return;
  }
  auto& q = q_[static_cast<std::size_t>(k)];
  const double e = s.error();
  q.sum_sq += e * e;
  q.max_abs = std::max(q.max_abs, std::fabs(e));
  ++q.n;
  q.window_sum_sq += e * e;
  ++q.window_n;
  last_tracked_ = k;
}

std::string TrackingStats::sublaw_text(double period_s) const {
  if (!cable_) return "";
  uint64_t total = 0;
  for (const auto n : sublaw_) total += n;
  std::string out;
  const char* names[] = {"none", "perturbation", "tensioning", "swing"};
  char buf[96];
  for (std::size_t i = 1; i < sublaw_.size(); ++i) {
    const double pct = total ? 100.0 * static_cast<double>(sublaw_[i]) / static_cast<double>(total) : 0.0;
    if (period_s > 0) {
      std::snprintf(buf, sizeof buf, "%s%s %.1f %% (%.1f s)", out.empty() ? "" : ", ", names[i], pct,
                    static_cast<double>(sublaw_[i]) * period_s);
    } else {
      std::snprintf(buf, sizeof buf, "%s%s %.1f %% (%llu samples)", out.empty() ? "" : ", ", names[i], pct,
                    static_cast<unsigned long long>(sublaw_[i]));
    }
    out += buf;
  }
  std::snprintf(buf, sizeof buf, "; slack %llu events, %llu samples while tensioning",
                static_cast<unsigned long long>(slack_events_), static_cast<unsigned long long>(slack_tensioning_));
  return out + buf;
}

uint64_t TrackingStats::tracking_samples() const {
  uint64_t n = 0;
  for (const auto& q : q_) n += q.n;
  return n;
}

std::string TrackingStats::window_text() {
  // Every quantity tracked in the window (the cable device tracks two, by sub-law); the one
  // tracked last when none was (nothing armed yet).
  std::string out;
  char buf[96];
  for (const auto& q : q_) {
    if (q.window_n == 0) continue;
    std::snprintf(buf, sizeof buf, "%s%s rms %6.2f %s", out.empty() ? "" : ", ", q.name,
                  std::sqrt(q.window_sum_sq / static_cast<double>(q.window_n)) * q.scale, q.unit);
    out += buf;
  }
  if (out.empty() && !seen_) {
    out = "tracking -";  // no ControllerState yet: the device's terms are not known
  } else if (out.empty()) {
    // Nothing tracked in the window: the quantity tracked last, else the device's first one.
    const auto& q = q_[static_cast<std::size_t>(last_tracked_ != 0 || !cable_ ? last_tracked_ : 1)];
    std::snprintf(buf, sizeof buf, "%s rms     - %s", q.name, q.unit);
    out = buf;
  }
  for (auto& x : q_) {
    x.window_sum_sq = 0;
    x.window_n = 0;
  }
  return out;
}

// ---------------------------------------------------------------- TrialSession

void TrialSession::on_status(const msg::SafetyStatus& s, double now_s) {
  const msg::SafetyState prev = state_;
  const bool first = !have_;
  have_ = true;
  state_ = s.state();
  reason_text_ = s.state_reason().to_string();
  const bool now_latched = latched();
  const bool was_latched = !first && (prev == msg::SAFETY_STATE_TRIPPED || prev == msg::SAFETY_STATE_ESTOPPED);
  if (now_latched && !was_latched) {
    Interruption i;
    i.at_s = now_s;
    i.state = state_;
    i.from_earlier_run = first;
    if (!s.latched_trips().empty()) {
      i.reason = s.latched_trips()[0].reason();
      i.detail = s.latched_trips()[0].detail().to_string();
    } else {
      i.detail = reason_text_;
    }
    stops_.push_back(i);
  }
  if (!stops_.empty()) {
    auto& last = stops_.back();
    if (state_ == msg::SAFETY_STATE_DISARMED && was_latched && last.reset_at_s < 0) last.reset_at_s = now_s;
    if (state_ == msg::SAFETY_STATE_ARMED && last.reset_at_s >= 0 && last.rearmed_at_s < 0) last.rearmed_at_s = now_s;
  }
  if (state_ == msg::SAFETY_STATE_ARMED) ever_armed_ = true;
}

std::vector<Interruption> TrialSession::take_new() {
  std::vector<Interruption> out(stops_.begin() + static_cast<std::ptrdiff_t>(announced_), stops_.end());
  announced_ = stops_.size();
  return out;
}

// ---------------------------------------------------------------- verdict

Verdict judge(const HealthInputs& in) {
  Verdict v;
  auto problem = [&](std::string s) {
    v.healthy = false;
    v.problems.push_back(std::move(s));
  };
  for (const auto& p : in.process_problems) problem(p);
  char buf[256];
  if (in.session) {
    for (const auto& i : in.session->interruptions()) {
      if (!i.is_failure()) continue;
      std::snprintf(buf, sizeof buf, "safety: %s at t=%.1f s: %s: %s", short_name(i.state), i.at_s, short_name(i.reason),
                    i.detail.c_str());
      problem(buf);
    }
  }
  for (std::size_t d = 0; d < in.loops.size(); ++d) {
    const LoopCounts& l = *in.loops[d];
    if (!l.any()) {
      problem("no samples from device " + std::to_string(d));
      continue;
    }
    if (in.configured_rate_hz > 0) {
      const double r = l.ticks_per_s();
      if (std::fabs(r - in.configured_rate_hz) > kRateTolerance * in.configured_rate_hz) {
        std::snprintf(buf, sizeof buf, "tick rate %.1f /s is not within %.1f %% of the configured %.0f /s", r,
                      kRateTolerance * 100, in.configured_rate_hz);
        problem(buf);
      }
    }
  }
  for (const auto* t : in.tracking) {
    if (t->fault()) problem("controller fault: " + t->fault_text());
  }
  if (in.expect_tracking) {
    uint64_t n = 0;
    for (const auto* t : in.tracking) n += t->tracking_samples();
    if (n == 0) problem("no tracking data while armed");
  }
  return v;
}

}  // namespace talus::launch
