// Each per-device check of talus/safety/checks.hpp on its own, on plain values: inside the limit
// nothing is added, just beyond it exactly one condition with the right reason, value, limit,
// device and sample sequence number. (monitor_test.cpp checks the same limits through the
// Monitor, fed with samples.)
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "talus/safety/checks.hpp"

using namespace talus;
using namespace talus::safety;

namespace {

constexpr int64_t kMs = 1'000'000;
const CheckSite kAt{msg::DEVICE_RIGHT, "right", 1'800'000'000'000'000'000, 42};

msg::SensorSample valid_sea_sample() {
  msg::SensorSample s;
  s.device_id(msg::DEVICE_RIGHT);
  s.device_kind(msg::DEVICE_KIND_SERIES_ELASTIC);
  s.valid().transmission(true);
  s.valid().spring(true);
  s.valid().motor_current(true);
  return s;
}

// The single condition `list` holds, checked for reason, site and value / limit.
void expect_one(const ConditionList& list, msg::TripReason reason, double value, double limit, uint64_t seq = 42) {
  ASSERT_EQ(list.size(), 1u);
  EXPECT_EQ(list[0].reason, reason);
  EXPECT_EQ(list[0].device_id, msg::DEVICE_RIGHT);
  EXPECT_EQ(list[0].time_ns, kAt.real_ns);
  EXPECT_EQ(list[0].sample_sequence_number, seq);
  EXPECT_DOUBLE_EQ(list[0].value, value);
  EXPECT_DOUBLE_EQ(list[0].limit, limit);
  EXPECT_NE(std::string(list[0].detail.data()).find("right"), std::string::npos) << list[0].detail.data();
}

}  // namespace

TEST(Checks, HardwareEstop) {
  ConditionList out;
  auto s = valid_sea_sample();
  check_hardware_estop(s, kAt, out);
  EXPECT_TRUE(out.empty());
  s.hw_estop_active(true);
  check_hardware_estop(s, kAt, out);
  expect_one(out, msg::TRIP_HARDWARE_ESTOP, 1.0, 0.0);
}

TEST(Checks, SampleValidity) {
  ConditionList out;
  auto s = valid_sea_sample();
  EXPECT_TRUE(check_sample_valid(s, msg::DEVICE_RIGHT, msg::DEVICE_KIND_SERIES_ELASTIC, kAt, out));
  EXPECT_TRUE(out.empty());
  // A cable device's channels are not needed on a series-elastic device, and the other way round.
  EXPECT_FALSE(check_sample_valid(s, msg::DEVICE_RIGHT, msg::DEVICE_KIND_CABLE, kAt, out));
  EXPECT_NE(std::string(out[0].detail.data()).find("series_elastic on the right topic (configured cable)"),
            std::string::npos)
      << out[0].detail.data();
  out.clear();
  EXPECT_FALSE(check_sample_valid(s, msg::DEVICE_LEFT, msg::DEVICE_KIND_SERIES_ELASTIC, kAt, out));
  out.clear();
  s.valid().spring(false);
  EXPECT_FALSE(check_sample_valid(s, msg::DEVICE_RIGHT, msg::DEVICE_KIND_SERIES_ELASTIC, kAt, out));
  expect_one(out, msg::TRIP_NON_FINITE, 0.0, 0.0);
  EXPECT_NE(std::string(out[0].detail.data()).find("spring channel"), std::string::npos);
  out.clear();
  s.valid().spring(true);
  s.toe_fsr_v(NAN);
  EXPECT_FALSE(check_sample_valid(s, msg::DEVICE_RIGHT, msg::DEVICE_KIND_SERIES_ELASTIC, kAt, out));
  ASSERT_EQ(out.size(), 1u) << "one condition for the first bad field";
  EXPECT_NE(std::string(out[0].detail.data()).find("toe_fsr_v is not finite"), std::string::npos);
  // Truth fields count only when present.
  out.clear();
  s.toe_fsr_v(0.0);
  s.truth().gait_phase(INFINITY);
  EXPECT_TRUE(check_sample_valid(s, msg::DEVICE_RIGHT, msg::DEVICE_KIND_SERIES_ELASTIC, kAt, out));
  s.truth().present(true);
  EXPECT_FALSE(check_sample_valid(s, msg::DEVICE_RIGHT, msg::DEVICE_KIND_SERIES_ELASTIC, kAt, out));
  EXPECT_NE(std::string(out[0].detail.data()).find("truth.gait_phase"), std::string::npos);
}

TEST(Checks, SampleAge) {
  TimingLimits T;
  ConditionList out;
  check_sample_age(true, T.sample_stale_ns, T, kAt, out);
  EXPECT_TRUE(out.empty()) << "at the limit is still fresh";
  check_sample_age(true, T.sample_stale_ns + 1, T, kAt, out);
  expect_one(out, msg::TRIP_SAMPLE_STALE, (T.sample_stale_ns + 1) * 1e-9, T.sample_stale_ns * 1e-9);
  out.clear();
  check_sample_age(false, 0, T, kAt, out);
  EXPECT_NE(std::string(out[0].detail.data()).find("no sensor sample from right yet"), std::string::npos);
}

TEST(Checks, AnkleAngleTripsBeyondAndWarnsInsideTheBand) {
  AnkleAngleLimits a;
  ConditionList out, warn;
  check_ankle_angle(0.0, a, kAt, out, warn);
  check_ankle_angle(a.max_rad - a.warn_band_rad, a, kAt, out, warn);
  check_ankle_angle(a.min_rad + a.warn_band_rad, a, kAt, out, warn);
  EXPECT_TRUE(out.empty());
  EXPECT_TRUE(warn.empty());
  check_ankle_angle(a.max_rad - 0.5 * a.warn_band_rad, a, kAt, out, warn);
  EXPECT_TRUE(out.empty());
  expect_one(warn, msg::TRIP_ANKLE_ANGLE, a.max_rad - 0.5 * a.warn_band_rad, a.max_rad);
  warn.clear();
  check_ankle_angle(a.max_rad, a, kAt, out, warn);
  EXPECT_TRUE(out.empty()) << "the limit itself is inside";
  warn.clear();
  check_ankle_angle(a.min_rad - 1e-6, a, kAt, out, warn);
  EXPECT_TRUE(warn.empty());
  expect_one(out, msg::TRIP_ANKLE_ANGLE, a.min_rad - 1e-6, a.min_rad);
}

TEST(Checks, AnkleVelocityBothDirections) {
  ConditionList out;
  check_ankle_velocity(15.0, 15.0, kAt, out);
  check_ankle_velocity(-15.0, 15.0, kAt, out);
  EXPECT_TRUE(out.empty());
  check_ankle_velocity(-15.01, 15.0, kAt, out);
  expect_one(out, msg::TRIP_ANKLE_VELOCITY, -15.01, -15.0);
}

TEST(Checks, SpringDeflectionAndPotentiometerSaturation) {
  const DeviceLimits L = series_elastic_defaults();
  ConditionList out;
  check_spring_deflection(std::nextafter(L.spring_sensor_range_m, 0.0), L, kAt, out);
  EXPECT_TRUE(out.empty());
  check_spring_deflection(-L.spring_sensor_range_m, L, kAt, out);
  expect_one(out, msg::TRIP_SPRING_DEFLECTION, -L.spring_sensor_range_m, -L.spring_sensor_range_m);
  EXPECT_NE(std::string(out[0].detail.data()).find("saturated"), std::string::npos);
  // A sensor reaching further than the spring: the mechanical limit is reported.
  DeviceLimits wide = L;
  wide.spring_sensor_range_m = 1.0;
  out.clear();
  check_spring_deflection(L.spring_deflection_max_m, wide, kAt, out);
  EXPECT_TRUE(out.empty());
  check_spring_deflection(L.spring_deflection_max_m + 1e-6, wide, kAt, out);
  expect_one(out, msg::TRIP_SPRING_DEFLECTION, L.spring_deflection_max_m + 1e-6, L.spring_deflection_max_m);
}

TEST(Checks, TransmissionTravel) {
  const DeviceLimits L = series_elastic_defaults();
  ConditionList out;
  check_transmission_travel(L.transmission_min_m, L, kAt, out);
  check_transmission_travel(L.transmission_max_m, L, kAt, out);
  EXPECT_TRUE(out.empty());
  check_transmission_travel(L.transmission_max_m + 1e-6, L, kAt, out);
  expect_one(out, msg::TRIP_TRANSMISSION_TRAVEL, L.transmission_max_m + 1e-6, L.transmission_max_m);
}

TEST(Checks, CableTension) {
  const DeviceLimits L = cable_defaults();
  ConditionList out;
  check_cable_tension(L.cable_tension_max_n, L, kAt, out);
  check_cable_tension(-L.cable_tension_max_n, L, kAt, out);
  EXPECT_TRUE(out.empty());
  check_cable_tension(L.cable_tension_max_n + 1.0, L, kAt, out);
  expect_one(out, msg::TRIP_CABLE_TENSION, L.cable_tension_max_n + 1.0, L.cable_tension_max_n);
}

TEST(Checks, MotorCurrentPeak) {
  const DeviceLimits L = series_elastic_defaults();
  ConditionList out;
  check_motor_current_peak(-L.motor_current_peak_a, L, kAt, out);
  EXPECT_TRUE(out.empty());
  check_motor_current_peak(-L.motor_current_peak_a - 0.01, L, kAt, out);
  expect_one(out, msg::TRIP_MOTOR_CURRENT_PEAK, -L.motor_current_peak_a - 0.01, -L.motor_current_peak_a);
}

TEST(Checks, WindingThermalOverItsLimit) {
  MotorThermalParams p;
  WindingThermalModel th(p);
  ConditionList out;
  th.reset(p.trip_fraction);
  check_winding_thermal(th, kAt, out);
  EXPECT_TRUE(out.empty()) << "at the trip fraction is still inside";
  th.reset(p.trip_fraction * 1.21);
  check_winding_thermal(th, kAt, out);
  expect_one(out, msg::TRIP_MOTOR_CURRENT_THERMAL, th.equivalent_current_a(), th.continuous_limit_a());
  EXPECT_NEAR(out[0].value, p.nominal_current_a * 1.1, 1e-9);
}

TEST(Checks, StuckSensorNamesTheReadingOfTheKind) {
  const StuckSensorParams p;
  ConditionList out;
  check_stuck_sensor(false, 1.0, 1.0, msg::DEVICE_KIND_CABLE, p, kAt, out);
  EXPECT_TRUE(out.empty());
  check_stuck_sensor(true, 0.06, 0.2, msg::DEVICE_KIND_CABLE, p, kAt, out);
  expect_one(out, msg::TRIP_STUCK_SENSOR, 0.06, p.window_s);
  EXPECT_NE(std::string(out[0].detail.data()).find("load cell reading unchanged for 60 ms"), std::string::npos)
      << out[0].detail.data();
  out.clear();
  check_stuck_sensor(true, 0.06, 0.002, msg::DEVICE_KIND_SERIES_ELASTIC, p, kAt, out);
  EXPECT_NE(std::string(out[0].detail.data()).find("spring potentiometer"), std::string::npos);
}

TEST(Checks, CommandFieldsDeviceCurrentAndFault) {
  const DeviceLimits L = series_elastic_defaults();
  msg::ActuatorCommand c;
  c.device_id(msg::DEVICE_RIGHT);
  c.mode(msg::MODE_TRACKING);
  c.motor_current_a(L.commanded_current_max_a);
  ConditionList out;
  check_command(c, L, kAt, out);
  EXPECT_TRUE(out.empty());
  c.motor_current_a(-L.commanded_current_max_a - 0.01);
  check_command(c, L, kAt, out);
  expect_one(out, msg::TRIP_COMMANDED_CURRENT, -L.commanded_current_max_a - 0.01, -L.commanded_current_max_a);
  out.clear();
  c.motor_current_a(0.0);
  c.torque_nm(NAN);
  c.device_id(msg::DEVICE_LEFT);
  check_command(c, L, kAt, out);
  ASSERT_EQ(out.size(), 1u) << "a non-finite command is not judged further";
  EXPECT_NE(std::string(out[0].detail.data()).find("torque_nm is not finite"), std::string::npos);
  out.clear();
  c.torque_nm(0.0);
  check_command(c, L, kAt, out);
  EXPECT_NE(std::string(out[0].detail.data()).find("for left on the right topic"), std::string::npos);
  out.clear();
  c.device_id(msg::DEVICE_RIGHT);
  c.mode(msg::MODE_FAULT);
  check_command(c, L, kAt, out);
  expect_one(out, msg::TRIP_CONTROLLER_FAULT, 1.0, 0.0);
}

TEST(Checks, CommandAgeInTimeAndInSamples) {
  const TimingLimits T;
  ConditionList out;
  check_command_age(true, T.command_stale_ns, 42, true, 42 + T.command_max_age_samples, T, kAt, out);
  EXPECT_TRUE(out.empty());
  check_command_age(true, T.command_stale_ns + kMs, 42, true, 42, T, kAt, out);
  expect_one(out, msg::TRIP_COMMAND_STALE, (T.command_stale_ns + kMs) * 1e-9, T.command_stale_ns * 1e-9);
  out.clear();
  const uint64_t newest = 43 + T.command_max_age_samples;
  check_command_age(true, 0, 42, true, newest, T, kAt, out);
  expect_one(out, msg::TRIP_COMMAND_STALE, static_cast<double>(newest - 42),
             static_cast<double>(T.command_max_age_samples), newest);
  out.clear();
  check_command_age(true, 0, 42, false, newest, T, kAt, out);
  EXPECT_TRUE(out.empty()) << "no sample: nothing to be behind";
  check_command_age(false, 0, 0, true, newest, T, kAt, out);
  EXPECT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].sample_sequence_number, 0u);
}

TEST(Checks, DeadlineMissesExceptLockstep) {
  const TimingLimits T;
  ConditionList out;
  check_deadline_misses(T.deadline_misses_max, T.deadline_misses_max, false, T, kAt, out);
  EXPECT_TRUE(out.empty());
  check_deadline_misses(0, T.deadline_misses_max + 1, true, T, kAt, out);
  EXPECT_TRUE(out.empty()) << "a lockstep bridge ticks when answered";
  check_deadline_misses(0, T.deadline_misses_max + 1, false, T, kAt, out);
  expect_one(out, msg::TRIP_DEADLINE_MISSED, T.deadline_misses_max + 1, T.deadline_misses_max);
  EXPECT_NE(std::string(out[0].detail.data()).find("actuator_command"), std::string::npos);
}

TEST(Checks, DuplicatePublishers) {
  ConditionList out;
  check_duplicate_publishers(-1, 1, kAt, out);
  check_duplicate_publishers(1, 0, kAt, out);
  EXPECT_TRUE(out.empty());
  check_duplicate_publishers(2, 1, kAt, out);
  expect_one(out, msg::TRIP_DUPLICATE_PUBLISHER, 2.0, 1.0);
  EXPECT_NE(std::string(out[0].detail.data()).find("a second bridge"), std::string::npos);
  out.clear();
  check_duplicate_publishers(1, 3, kAt, out);
  EXPECT_NE(std::string(out[0].detail.data()).find("3 publishers of right commands"), std::string::npos);
}
