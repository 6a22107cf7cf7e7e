// Generic sensor models: encoder and ADC quantisation, FSR 402 divider, ch. 5 filters.
#include <gtest/gtest.h>

#include <cmath>

#include "talus/sim/sensors.hpp"

using namespace talus::sim;

namespace {
constexpr double kPi = 3.14159265358979323846;
}

TEST(QuadratureEncoder, FourEdgesPerLineGive4096CountsPerRev) {
  QuadratureEncoder enc({1024.0, 4});
  EXPECT_DOUBLE_EQ(enc.counts_per_rev(), 4096.0);
  EXPECT_NEAR(enc.resolution_rad(), 2.0 * kPi / 4096.0, 1e-15);
  EXPECT_EQ(enc.count(2.0 * kPi), 4096);
  EXPECT_EQ(enc.count(-2.0 * kPi), -4096);
  EXPECT_EQ(enc.count(0.0), 0);
}

TEST(QuadratureEncoder, QuantisationErrorWithinHalfCountAndStepIsOneCount) {
  QuadratureEncoder enc;
  const double res = enc.resolution_rad();
  double max_err = 0.0;
  for (int k = -20000; k <= 20000; ++k) {
    const double a = k * 0.37e-3;
    const double err = enc.angle_from_count(enc.count(a)) - a;
    max_err = std::max(max_err, std::abs(err));
  }
  EXPECT_LE(max_err, 0.5 * res + 1e-15);
  EXPECT_GT(max_err, 0.45 * res);  // really quantised, not pass-through
  // Crossing an edge changes the count by exactly one.
  EXPECT_EQ(enc.count(0.49 * res), 0);
  EXPECT_EQ(enc.count(0.51 * res), 1);
  EXPECT_EQ(enc.count(-0.51 * res), -1);
}

TEST(Adc, TwelveBitLsbQuantisationAndRails) {
  Adc adc({12, 0.0, 5.0, 0.0}, 1);
  EXPECT_NEAR(adc.lsb_v(), 5.0 / 4096.0, 1e-15);
  EXPECT_EQ(adc.max_code(), 4095u);
  EXPECT_EQ(adc.sample(0.0), 0u);
  EXPECT_EQ(adc.sample(-1.0), 0u);     // below rail
  EXPECT_EQ(adc.sample(5.0), 4095u);   // at rail
  EXPECT_EQ(adc.sample(12.0), 4095u);  // above rail
  EXPECT_EQ(adc.sample(2.5), 2048u);
  EXPECT_EQ(adc.sample(adc.lsb_v() * 0.49), 0u);
  EXPECT_EQ(adc.sample(adc.lsb_v() * 0.51), 1u);
  double max_err = 0.0;
  for (int k = 0; k < 10000; ++k) {
    const double v = 0.001 + k * 4.99e-4;
    max_err = std::max(max_err, std::abs(adc.code_to_volts(adc.sample(v)) - v));
  }
  EXPECT_LE(max_err, 0.5 * adc.lsb_v() + 1e-12);
}

TEST(Adc, NoiseHasRequestedRmsAndIsSeeded) {
  Adc a({16, -1.0, 1.0, 0.01}, 42), b({16, -1.0, 1.0, 0.01}, 42), c({16, -1.0, 1.0, 0.01}, 43);
  double sum = 0.0, sum2 = 0.0;
  bool any_diff = false;
  const int n = 20000;
  for (int k = 0; k < n; ++k) {
    const double va = a.add_noise_and_clip(0.0);
    EXPECT_EQ(va, b.add_noise_and_clip(0.0));
    any_diff |= (va != c.add_noise_and_clip(0.0));
    sum += va;
    sum2 += va * va;
  }
  EXPECT_TRUE(any_diff);
  EXPECT_NEAR(sum / n, 0.0, 5.0 * 0.01 / std::sqrt(n));
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.01, 0.0005);
  a.set_noise_enabled(false);
  EXPECT_EQ(a.add_noise_and_clip(0.123), 0.123);
}

TEST(Fsr402, DatasheetPointsAndOpenCircuit) {
  Fsr402 fsr;
  EXPECT_DOUBLE_EQ(fsr.resistance_ohm(0.0), 10.0e6);
  EXPECT_DOUBLE_EQ(fsr.resistance_ohm(0.05), 10.0e6);  // below 0.1 N actuation
  EXPECT_NEAR(fsr.resistance_ohm(0.2), 30.0e3, 30.0);
  EXPECT_NEAR(fsr.resistance_ohm(1.0), 6.0e3, 6.0);
  EXPECT_NEAR(fsr.resistance_ohm(10.0), 1.0e3, 1.0);
  EXPECT_NEAR(fsr.resistance_ohm(100.0), 250.0, 0.5);
  EXPECT_NEAR(fsr.resistance_ohm(700.0), 250.0, 0.5);  // saturated
  // 10 kOhm divider at 5 V: 1 N -> 5*10/(10+6) = 3.125 V.
  EXPECT_NEAR(fsr.divider_voltage(1.0), 3.125, 1e-3);
  EXPECT_NEAR(fsr.divider_voltage(0.0), 5.0 * 10e3 / (10e3 + 10e6), 1e-9);
}

TEST(Fsr402, DividerMonotoneInRangeAndInvertible) {
  Fsr402 fsr;
  double prev = -1.0;
  for (double f = 0.0; f <= 1000.0; f += 0.05) {
    const double v = fsr.divider_voltage(f);
    EXPECT_GE(v, 0.0);
    EXPECT_LE(v, 5.0);
    EXPECT_GE(v, prev) << "at " << f << " N";
    if (f > 0.1 && f < 100.0) {
      EXPECT_GT(v, prev) << "strictly in the sensing range, " << f;
    }
    prev = v;
  }
  for (double f : {0.15, 0.5, 2.0, 7.0, 30.0, 90.0}) {
    EXPECT_NEAR(fsr.force_from_voltage(fsr.divider_voltage(f)), f, 1e-6 * f);
  }
  EXPECT_EQ(fsr.force_from_voltage(fsr.divider_voltage(0.0)), 0.0);
}

TEST(MovingMean, MeanOfLastWindowSamples) {
  MovingMean m(4);
  EXPECT_DOUBLE_EQ(m.push(1.0), 1.0);
  EXPECT_DOUBLE_EQ(m.push(3.0), 2.0);
  EXPECT_DOUBLE_EQ(m.push(5.0), 3.0);
  EXPECT_FALSE(m.full());
  EXPECT_DOUBLE_EQ(m.push(7.0), 4.0);
  EXPECT_TRUE(m.full());
  EXPECT_DOUBLE_EQ(m.push(9.0), 6.0);  // 3 5 7 9
  for (int k = 0; k < 100001; ++k) m.push(1e6 + 0.1 * (k % 7));
  // No drift of the running sum: after 1e5 pushes the mean is still exact.
  m.push(1e6 + 1.0);
  m.push(1e6 + 2.0);
  m.push(1e6 + 3.0);
  EXPECT_NEAR(m.push(1e6 + 4.0), 1e6 + 2.5, 1e-9);
}

TEST(VelocityEstimator, RampGivesSlopeForBothOrders) {
  const double slope = 0.123, dt = 1e-3;
  VelocityEstimator d({10, VelocityOrder::DifferenceThenMean});
  VelocityEstimator m({10, VelocityOrder::MeanThenDifference});
  EXPECT_EQ(d.update(0.0, dt), 0.0);  // first sample: no velocity yet
  m.update(0.0, dt);
  double vd = 0.0, vm = 0.0;
  for (int k = 1; k <= 30; ++k) {
    vd = d.update(slope * k * dt, dt);
    vm = m.update(slope * k * dt, dt);
    EXPECT_NEAR(vd, slope, 1e-9) << k;  // difference of a ramp is exact from sample 2
    if (k >= 10) {                      // once the window is full
      EXPECT_NEAR(vm, slope, 1e-9) << k;
    }
  }
  // Mean filter delays the position by (N-1)/2 samples.
  EXPECT_NEAR(m.filtered_position(), slope * (30 - 4.5) * dt, 1e-12);
}

TEST(VelocityEstimator, MeanFilterAveragesEncoderQuantisation) {
  // Slow ramp through a quantiser: single differences are 0 or one count/dt, the mean of 10
  // is within one count/(10 dt) of the truth.
  QuadratureEncoder enc;
  const double dt = 1e-3, w = 2.0;  // rad/s: 1.3 counts per sample
  VelocityEstimator est({10, VelocityOrder::DifferenceThenMean});
  for (int k = 0; k < 200; ++k) {
    const double v = est.update(enc.angle_from_count(enc.count(w * k * dt)), dt);
    if (k > 20) {
      EXPECT_NEAR(v, w, enc.resolution_rad() / (10 * dt) + 1e-12);
    }
  }
}
