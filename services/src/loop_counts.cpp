#include "talus/loop_counts.hpp"

namespace talus {

void LoopCounts::on_sample(uint64_t seq, int64_t publish_ns, const msg::BridgeCounters& c) {
  if (have_ && seq <= last_seq_) {
    // The bridge started over (restart): bank this run, count the next one from its start.
    done_.ticks += last_seq_ - first_seq_ + 1;
    done_.intervals += last_seq_ - first_seq_;
    done_.missing += cur_missing_;
    done_.deadlines += last_c_.overruns() - first_c_.overruns();
    done_.late += last_c_.answers_late() - first_c_.answers_late();
    done_.seconds += static_cast<double>(last_ns_ - first_ns_) * 1e-9;
    have_ = false;
  }
  if (!have_) {
    have_ = true;
    first_seq_ = last_seq_ = seq;
    first_ns_ = last_ns_ = publish_ns;
    first_c_ = last_c_ = c;
    cur_missing_ = 0;
    win_seq_ = seq;
    win_ns_ = publish_ns;
    return;
  }
  cur_missing_ += seq - last_seq_ - 1;
  last_seq_ = seq;
  last_ns_ = publish_ns;
  last_c_ = c;
}

uint64_t LoopCounts::ticks() const { return done_.ticks + (have_ ? last_seq_ - first_seq_ + 1 : 0); }
uint64_t LoopCounts::missed_deadlines() const {
  return done_.deadlines + (have_ ? last_c_.overruns() - first_c_.overruns() : 0);
}
uint64_t LoopCounts::answers_late() const {
  return done_.late + (have_ ? last_c_.answers_late() - first_c_.answers_late() : 0);
}

double LoopCounts::ticks_per_s() const {
  const double s = done_.seconds + (have_ ? static_cast<double>(last_ns_ - first_ns_) * 1e-9 : 0.0);
  const uint64_t intervals = done_.intervals + (have_ ? last_seq_ - first_seq_ : 0);
  return s > 0 ? static_cast<double>(intervals) / s : 0.0;
}

double LoopCounts::window_ticks_per_s() {
  if (!have_ || last_seq_ <= win_seq_ || last_ns_ <= win_ns_) return 0.0;
  const double r = static_cast<double>(last_seq_ - win_seq_) / (static_cast<double>(last_ns_ - win_ns_) * 1e-9);
  win_seq_ = last_seq_;
  win_ns_ = last_ns_;
  return r;
}

}  // namespace talus
