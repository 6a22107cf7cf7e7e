#include <gtest/gtest.h>

#include "talus/histogram.hpp"
#include "talus/loop.hpp"

using talus::DeadlineSchedule;
using talus::LatencyHistogram;

constexpr int64_t kMs = 1'000'000;

TEST(DeadlineSchedule, OnTimeWakeupsAdvanceByOnePeriod) {
  DeadlineSchedule s(kMs, 10 * kMs);
  for (int i = 0; i < 5; ++i) {
    EXPECT_EQ(s.next_deadline(), (10 + i) * kMs);
    s.on_wake(s.next_deadline() + 20'000);  // 20 us late
  }
  EXPECT_EQ(s.stats().cycles, 5u);
  EXPECT_EQ(s.stats().overruns, 0u);
  EXPECT_EQ(s.stats().jitter.max(), 20'000);
}

TEST(DeadlineSchedule, LateWakeupKeepsAbsoluteSchedule) {
  DeadlineSchedule s(kMs, 0);
  s.on_wake(600'000);  // 0.6 ms late, less than a period: no drift, no overrun
  EXPECT_EQ(s.next_deadline(), kMs);
  EXPECT_EQ(s.stats().overruns, 0u);
}

TEST(DeadlineSchedule, OverrunSkipsMissedDeadlines) {
  DeadlineSchedule s(kMs, 0);
  s.on_wake(3 * kMs + 200'000);  // slept through 3 deadlines
  EXPECT_EQ(s.stats().overruns, 1u);
  EXPECT_EQ(s.stats().skipped_periods, 3u);
  EXPECT_EQ(s.next_deadline(), 4 * kMs);  // next future deadline, not a burst of catch-up cycles
  EXPECT_GT(s.next_deadline(), 3 * kMs + 200'000);
}

// Catching up: a wake-up 3 periods late is one missed deadline, and the 3 cycles it missed
// run back to back (their deadlines are past), so no cycle is lost.
TEST(DeadlineSchedule, CatchUpRunsTheMissedCyclesBackToBack) {
  DeadlineSchedule s(kMs, 0, 10);
  int64_t now = 3 * kMs + 200'000;
  s.on_wake(now);
  EXPECT_EQ(s.stats().overruns, 1u);
  EXPECT_EQ(s.stats().skipped_periods, 0u);
  EXPECT_EQ(s.next_deadline(), kMs) << "the next cycle is due already";
  for (int i = 0; i < 3; ++i) {
    now += 50'000;  // each catch-up cycle takes 50 us
    EXPECT_LE(s.next_deadline(), now);
    s.on_wake(now);
  }
  EXPECT_EQ(s.next_deadline(), 4 * kMs) << "caught up: back on the absolute schedule";
  EXPECT_GT(s.next_deadline(), now);
  EXPECT_EQ(s.stats().cycles, 4u) << "one cycle per period, none dropped";
  EXPECT_EQ(s.stats().skipped_periods, 0u);
}

TEST(DeadlineSchedule, TooFarBehindSkipsInsteadOfBursting) {
  DeadlineSchedule s(kMs, 0, 10);
  s.on_wake(25 * kMs + 1);
  EXPECT_EQ(s.stats().overruns, 1u);
  EXPECT_EQ(s.stats().skipped_periods, 25u);
  EXPECT_EQ(s.next_deadline(), 26 * kMs);
  EXPECT_THROW(DeadlineSchedule(kMs, 0, -1), std::invalid_argument);
}

TEST(DeadlineSchedule, ExactlyOnePeriodLateIsAnOverrun) {
  DeadlineSchedule s(kMs, 0);
  s.on_wake(kMs);
  EXPECT_EQ(s.stats().overruns, 1u);
  EXPECT_EQ(s.next_deadline(), 2 * kMs);
}

TEST(DeadlineSchedule, RejectsNonPositivePeriod) { EXPECT_THROW(DeadlineSchedule(0, 0), std::invalid_argument); }

TEST(LatencyHistogram, PercentilesWithinResolution) {
  LatencyHistogram h;
  for (int i = 1; i <= 1000; ++i) h.record(i * 1000);  // 1 us .. 1 ms uniform
  EXPECT_EQ(h.count(), 1000u);
  EXPECT_EQ(h.max(), 1'000'000);
  EXPECT_EQ(h.min(), 1000);
  EXPECT_NEAR(static_cast<double>(h.percentile(50)), 500'000, 500'000 * 0.04);
  EXPECT_NEAR(static_cast<double>(h.percentile(99)), 990'000, 990'000 * 0.04);
  EXPECT_EQ(h.percentile(100), 1'000'000);
  EXPECT_NEAR(h.mean(), 500'500, 1);
}

TEST(LatencyHistogram, BucketsAreMonotoneAndCoverValues) {
  int prev = -1;
  for (int64_t v = 0; v < (int64_t{1} << 36); v = v * 3 / 2 + 1) {
    const int b = LatencyHistogram::bucket_of(v);
    EXPECT_GE(b, prev);
    EXPECT_GE(LatencyHistogram::bucket_upper(b), v);
    if (b > 0) {
      EXPECT_LT(LatencyHistogram::bucket_upper(b - 1), v);
    }
    prev = b;
  }
}

TEST(LatencyHistogram, EmptyAndNegative) {
  LatencyHistogram h;
  EXPECT_EQ(h.percentile(99), 0);
  h.record(-5);
  EXPECT_EQ(h.max(), 0);
}

TEST(PeriodicLoop, RunsAndStops) {
  talus::PeriodicLoop loop(kMs);
  int n = 0;
  loop.run([&] { return ++n < 20; }, [] { return true; });
  EXPECT_EQ(n, 20);
  EXPECT_EQ(loop.stats().cycles, 20u);
}
