#include "session.hpp"

#include <cmath>
#include <cstdio>

#include "talus/enum_names.hpp"

namespace talus::launch {

// ---------------------------------------------------------------- TrackingStats

double TrackingStats::Quantity::rms() const { return n ? std::sqrt(sum_sq / static_cast<double>(n)) * scale : NAN; }

void TrackingStats::set_period_s(double period_s) {
  settle_samples_ = period_s > 0 ? static_cast<uint64_t>(std::ceil(kTensionSettleS / period_s - 1e-9)) : 30;
}

void TrackingStats::on_state(const msg::ControllerState& s, bool armed) {
  strides_ = s.stride_count();
  seen_ = true;
  if (s.law() == msg::LAW_SWITCHED_CABLE) cable_ = true;
  if (s.mode() == msg::MODE_FAULT && !fault_) {
    fault_ = true;
    fault_text_ = s.fault_reason().to_string();
  }
  if (!armed || s.mode() != msg::MODE_TRACKING || !std::isfinite(s.error())) {
    in_window_ = false;  // a window cut by a disarm or trip is not a stride's measure
    last_reference_n_ = NAN;
    return;
  }
  if (cable_) on_cable(s);
  const int k = static_cast<int>(s.tracked());
  if (k < 0 || k >= static_cast<int>(q_.size())) return;
  const msg::SubLaw sub_law = s.active_sublaw();
  const int sub = static_cast<int>(sub_law);
  if (sub >= 0 && sub < static_cast<int>(sublaw_.size())) ++sublaw_[static_cast<std::size_t>(sub)];
  if (s.tracked() == msg::TRACKED_CABLE_TENSION_N) {
    const bool slack = s.cable_slack();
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

void TrackingStats::on_cable(const msg::ControllerState& s) {
  const msg::SubLaw sub = s.active_sublaw();
  if (sub == msg::SUBLAW_TENSIONING && s.tracked() == msg::TRACKED_CABLE_TENSION_N) {
    const double td = s.reference();
    settled_for_ = td == last_reference_n_ ? settled_for_ + 1 : 0;
    last_reference_n_ = td;
    if (settled_for_ >= settle_samples_ && td > 0.0) {
      const double rel = std::fabs(s.error()) / td;
      band_.max_relative_error = band_.samples ? std::max(band_.max_relative_error, rel) : rel;
      ++band_.samples;
      band_.within_20_percent += rel <= 0.20;
    }
  } else {
    last_reference_n_ = NAN;
  }
  if (sub != msg::SUBLAW_PERTURBATION) {
    close_perturbation_window();
    return;
  }
  if (!in_window_) {
    in_window_ = true;
    window_prescribed_ = 0.0;
    window_achieved_ = -INFINITY;
  }
  // q_d = q_h + b + blend (IFAC eq. 15 with Talus's onset blend): once the blend is gone the ankle's
  // own perturbation is q - q_h.
  const double b = s.perturbation_prescribed();
  const double blend = s.reference() - s.healthy_reference() - b;
  if (b > 0.0 && std::fabs(blend) < 1e-6) {
    window_prescribed_ = std::max(window_prescribed_, b);
    window_achieved_ = std::max(window_achieved_, s.measured() - s.healthy_reference());
  }
}

void TrackingStats::close_perturbation_window() {
  if (!in_window_) return;
  in_window_ = false;
  if (!(window_prescribed_ > 1e-3)) return;  // the bump had not begun (a window cut short)
  const double ratio = window_achieved_ / window_prescribed_;
  peaks_.min_ratio = peaks_.windows ? std::min(peaks_.min_ratio, ratio) : ratio;
  ratio_sum_ += ratio;
  ++peaks_.windows;
  peaks_.mean_ratio = ratio_sum_ / peaks_.windows;
}

std::string TrackingStats::stride_text() const {
  if (!cable_) return "";
  char buf[192];
  std::string out;
  if (band_.samples) {
    std::snprintf(buf, sizeof buf, "tension within +-20 %% of T_d in %.1f %% of %llu settled samples (max %.1f %%)",
                  100.0 * static_cast<double>(band_.within_20_percent) / static_cast<double>(band_.samples),
                  static_cast<unsigned long long>(band_.samples), 100.0 * band_.max_relative_error);
  } else {
    std::snprintf(buf, sizeof buf, "tension: no settled T_d yet");
  }
  out = buf;
  if (peaks_.windows) {
    std::snprintf(buf, sizeof buf,
                  "; perturbation peak %.0f %% of the prescribed at least (mean %.0f %%) over %u strides",
                  100.0 * peaks_.min_ratio, 100.0 * peaks_.mean_ratio, peaks_.windows);
  } else {
    std::snprintf(buf, sizeof buf, "; perturbation: no complete bump yet");
  }
  return out + buf;
}

std::vector<TrackingStats::Figure> TrackingStats::figures(double period_s) const {
  std::vector<Figure> f;
  const char* keys[] = {"heel_error_mm", "ankle_error_perturbation_deg", "tension_error_tensioning_n"};
  for (std::size_t i = 0; i < q_.size(); ++i) {
    const auto& q = q_[i];
    if (!q.n) continue;
    f.push_back({std::string(keys[i]) + ".rms", q.rms()});
    f.push_back({std::string(keys[i]) + ".max", q.max_abs * q.scale});
    f.push_back({std::string(keys[i]) + ".samples", static_cast<double>(q.n), true});
  }
  f.push_back({"strides", static_cast<double>(strides_), true});
  if (!cable_) return f;
  const char* subs[] = {"none", "perturbation", "tensioning", "swing"};
  for (std::size_t i = 1; i < sublaw_.size(); ++i) {
    f.push_back({std::string("sublaw_s.") + subs[i], static_cast<double>(sublaw_[i]) * period_s});
  }
  f.push_back({"slack_events", static_cast<double>(slack_events_), true});
  f.push_back({"slack_samples_tensioning", static_cast<double>(slack_tensioning_), true});
  f.push_back({"tension_band.settled_samples", static_cast<double>(band_.samples), true});
  if (band_.samples) {
    f.push_back({"tension_band.within_20_percent_fraction",
                 static_cast<double>(band_.within_20_percent) / static_cast<double>(band_.samples), true});
    f.push_back({"tension_band.max_relative_error", band_.max_relative_error});
  }
  f.push_back({"perturbation_peak.strides", static_cast<double>(peaks_.windows), true});
  if (peaks_.windows) {
    f.push_back({"perturbation_peak.min_ratio", peaks_.min_ratio});
    f.push_back({"perturbation_peak.mean_ratio", peaks_.mean_ratio});
  }
  return f;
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
      std::snprintf(buf, sizeof buf, "safety: %s at t=%.1f s: %s: %s", short_name(i.state), i.at_s,
                    short_name(i.reason), i.detail.c_str());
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
  for (const auto& r : in.recorded) {
    if (!r.closed) {
      problem(r.recording + " has no trial_end: the recorder did not close it (talus-mcap recover)");
    } else if (r.recorded_ticks == 0 && r.launcher_ticks > 0) {
      problem(r.recording + " holds no samples of " + r.device + " (the launcher saw " +
              std::to_string(r.launcher_ticks) + "): the recorder never received them");
    } else if (static_cast<double>(r.recorded_ticks) <
               (1.0 - kRecordingTolerance) * static_cast<double>(r.launcher_ticks)) {
      problem(r.recording + " holds " + std::to_string(r.recorded_ticks) + " samples of " + r.device +
              ", the launcher saw " + std::to_string(r.launcher_ticks) + ": part of the trial is not recorded");
    }
  }
  return v;
}

}  // namespace talus::launch
