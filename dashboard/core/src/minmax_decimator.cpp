#include "talus/dashboard/minmax_decimator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace talus::dashboard {

namespace {
int64_t floor_to(int64_t t, int64_t w) {
  int64_t q = t / w;
  if (t % w != 0 && t < 0) --q;
  return q * w;
}
void fold(Column& c, double v) {
  if (!std::isfinite(v)) {
    ++c.non_finite;
    return;
  }
  if (c.count == 0) {
    c.min = c.max = v;
  } else {
    c.min = std::min(c.min, v);
    c.max = std::max(c.max, v);
  }
  ++c.count;
}
}  // namespace

MinMaxDecimator::MinMaxDecimator(int64_t column_ns, std::size_t capacity) : column_ns_(column_ns), ring_(capacity) {
  if (column_ns <= 0) throw std::invalid_argument("MinMaxDecimator: column width must be > 0 ns");
  if (capacity == 0) throw std::invalid_argument("MinMaxDecimator: capacity must be > 0");
}

void MinMaxDecimator::close_open() {
  if (!has_open_) return;
  if (size_ == ring_.size()) {  // nobody took them: the oldest goes
    head_ = (head_ + 1) % ring_.size();
    --size_;
    ++dropped_;
  }
  ring_[(head_ + size_) % ring_.size()] = open_;
  ++size_;
  has_open_ = false;
  open_ = Column{};
}

void MinMaxDecimator::add(int64_t t_ns, double value) {
  ++samples_;
  const int64_t start = floor_to(t_ns, column_ns_);
  if (has_open_ && start > open_.t_ns) close_open();
  if (!has_open_) {
    open_ = Column{};
    open_.t_ns = start;
    has_open_ = true;
  }
  fold(open_, value);
}

void MinMaxDecimator::flush_before(int64_t now_ns) {
  if (has_open_ && now_ns >= open_.t_ns + column_ns_) close_open();
}

std::size_t MinMaxDecimator::take(std::vector<Column>& out) {
  const std::size_t n = size_;
  for (std::size_t i = 0; i < n; ++i) out.push_back(ring_[(head_ + i) % ring_.size()]);
  head_ = size_ = 0;
  return n;
}

std::vector<Column> decimate(const std::vector<int64_t>& t, const std::vector<double>& v, int64_t t0_ns, int64_t t1_ns,
                             std::size_t columns) {
  std::vector<Column> out;
  if (columns == 0 || t1_ns <= t0_ns || t.size() != v.size()) return out;
  const double width = static_cast<double>(t1_ns - t0_ns) / static_cast<double>(columns);
  auto it = std::lower_bound(t.begin(), t.end(), t0_ns);
  std::size_t i = static_cast<std::size_t>(it - t.begin());
  Column c{};
  std::size_t current = columns;  // none
  for (; i < t.size() && t[i] < t1_ns; ++i) {
    std::size_t k = static_cast<std::size_t>(static_cast<double>(t[i] - t0_ns) / width);
    if (k >= columns) k = columns - 1;
    if (k != current) {
      if (current != columns && (c.count || c.non_finite)) out.push_back(c);
      c = Column{};
      c.t_ns = t0_ns + static_cast<int64_t>(static_cast<double>(k) * width);
      current = k;
    }
    fold(c, v[i]);
  }
  if (current != columns && (c.count || c.non_finite)) out.push_back(c);
  return out;
}

}  // namespace talus::dashboard
