#pragma once
// Fixed-memory latency histogram (log-linear buckets, ~3 % resolution from 1 ns to ~70 s).
// record() and percentile() never allocate, so it can live inside a real-time loop.
#include <array>
#include <cstdint>

namespace talus {

class LatencyHistogram {
 public:
  static constexpr int kSubBits = 5;   // 32 sub-buckets per power of two
  static constexpr int kOctaves = 37;  // up to 2^37 ns ~ 137 s
  static constexpr int kBuckets = kOctaves << kSubBits;

  void record(int64_t value_ns);
  void reset();

  uint64_t count() const { return count_; }
  int64_t max() const { return max_; }
  int64_t min() const { return count_ ? min_ : 0; }
  double mean() const { return count_ ? static_cast<double>(sum_) / static_cast<double>(count_) : 0.0; }
  // Upper edge of the bucket holding the p-th percentile (p in [0, 100]); 0 when empty.
  int64_t percentile(double p) const;

  static int bucket_of(int64_t value_ns);
  static int64_t bucket_upper(int bucket);

 private:
  std::array<uint64_t, kBuckets> counts_{};
  uint64_t count_ = 0;
  int64_t max_ = 0;
  int64_t min_ = 0;
  int64_t sum_ = 0;
};

}  // namespace talus
