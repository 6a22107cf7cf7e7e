#include "talus/histogram.hpp"

#include <algorithm>
#include <cmath>

namespace talus {

int LatencyHistogram::bucket_of(int64_t v) {
  if (v < (1 << kSubBits)) return static_cast<int>(std::max<int64_t>(v, 0));  // exact below 32 ns
  const int msb = 63 - __builtin_clzll(static_cast<unsigned long long>(v));
  const int octave = msb - kSubBits + 1;
  if (octave >= kOctaves) return kBuckets - 1;
  const int sub = static_cast<int>((v >> (msb - kSubBits)) & ((1 << kSubBits) - 1));
  return (octave << kSubBits) + sub;
}

int64_t LatencyHistogram::bucket_upper(int b) {
  if (b < (1 << kSubBits)) return b;
  const int octave = b >> kSubBits;
  const int sub = b & ((1 << kSubBits) - 1);
  const int shift = octave - 1;
  return ((int64_t{(1 << kSubBits) + sub + 1}) << shift) - 1;
}

void LatencyHistogram::record(int64_t v) {
  if (v < 0) v = 0;
  ++counts_[static_cast<std::size_t>(bucket_of(v))];
  if (count_ == 0 || v < min_) min_ = v;
  if (v > max_) max_ = v;
  ++count_;
  sum_ += v;
}

void LatencyHistogram::reset() { *this = LatencyHistogram{}; }

int64_t LatencyHistogram::percentile(double p) const {
  if (count_ == 0) return 0;
  const double clamped = std::min(100.0, std::max(0.0, p));
  const uint64_t rank =
      std::max<uint64_t>(1, static_cast<uint64_t>(std::ceil(clamped / 100.0 * static_cast<double>(count_))));
  uint64_t seen = 0;
  for (int b = 0; b < kBuckets; ++b) {
    seen += counts_[static_cast<std::size_t>(b)];
    if (seen >= rank) return std::min(bucket_upper(b), max_);
  }
  return max_;
}

}  // namespace talus
