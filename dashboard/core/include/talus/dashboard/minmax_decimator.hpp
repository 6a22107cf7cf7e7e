#pragma once
// Min/max decimation of a 1 kHz series into fixed-width time columns (one per plot pixel
// column): every column keeps the smallest and the largest value that fell into it, so a
// one-sample spike is never averaged away. Pure: time is passed in, memory is fixed.
//
//   MinMaxDecimator d(10'000'000 /* 10 ms columns */, 4096);
//   d.add(t_ns, value);            // the DDS side, any rate
//   d.take(out);                   // the frame side: every column completed since the last take
#include <cstddef>
#include <cstdint>
#include <vector>

namespace talus::dashboard {

struct Column {
  int64_t t_ns = 0;  // start of the column (a multiple of the column width)
  double min = 0;
  double max = 0;
  uint32_t count = 0;  // finite samples in it
  uint32_t non_finite = 0;
};

class MinMaxDecimator {
 public:
  // `column_ns` > 0; `capacity` completed columns are kept until taken (older ones are dropped
  // and counted when nobody takes them).
  MinMaxDecimator(int64_t column_ns, std::size_t capacity);

  // A sample at `t_ns`. A sample older than the open column is folded into it (clocks of two
  // writers may disagree by a little; nothing is reordered). NaN/inf count as non_finite.
  void add(int64_t t_ns, double value);
  // Closes the open column when `now_ns` is past its end (so a stream that stops still shows
  // its last column).
  void flush_before(int64_t now_ns);
  // Appends the completed columns (oldest first) to `out`; returns how many.
  std::size_t take(std::vector<Column>& out);
  // The column still being filled (count == 0 and non_finite == 0 when there is none).
  const Column& open_column() const { return open_; }

  int64_t column_ns() const { return column_ns_; }
  uint64_t dropped_columns() const { return dropped_; }
  uint64_t samples() const { return samples_; }

 private:
  void close_open();
  int64_t column_ns_;
  std::vector<Column> ring_;
  std::size_t head_ = 0, size_ = 0;
  Column open_{};
  bool has_open_ = false;
  uint64_t dropped_ = 0, samples_ = 0;
};

// Decimates a finished series (review mode) into `columns` columns over [t0_ns, t1_ns).
// `t` must be ascending. Empty columns are left out.
std::vector<Column> decimate(const std::vector<int64_t>& t, const std::vector<double>& v, int64_t t0_ns, int64_t t1_ns,
                             std::size_t columns);

}  // namespace talus::dashboard
