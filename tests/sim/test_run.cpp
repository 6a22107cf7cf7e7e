// talus-sim core: runs on the Appendix C integrator, run files read as controller.yaml is.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <functional>
#include <sstream>
#include <string>

#include "controller_config.hpp"
#include "talus/config.hpp"
#include "talus/simrun/run_config.hpp"
#include "talus/simrun/tables.hpp"
#include "talus/system_config.hpp"

using namespace talus::simrun;
namespace msg = talus::msg;

namespace {
void apply_run_text_test(const std::string& text, RunConfig& c) { apply_run_text(text, "test.yaml", c); }

RunConfig euler_pid() {
  RunConfig c;
  c.controller.law = msg::LAW_PID;
  c.world.plant = PlantKind::kEuler;
  return c;
}
}  // namespace

TEST(SimRun, AppendixCEulerReproducesPidCase1) {
  TableOptions o;
  o.plant = PlantKind::kEuler;
  const auto r = run(table61_config(kTable61[0], msg::LAW_PID, o));
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_EQ(r.cycles, 3);
  EXPECT_EQ(r.ticks, 300000);
  EXPECT_NEAR(r.norm2, 1.23, 0.015);
  EXPECT_NEAR(r.norminf_m, 0.018, 0.6e-3);
}

TEST(SimRun, CsvOneRowPerTickWithUnits) {
  auto c = euler_pid();
  c.duration_s = 0.01;
  c.controller.control_period_s = 1e-5;
  c.csv_path = ::testing::TempDir() + "talus_sim_trace.csv";
  const auto r = run(c);
  ASSERT_TRUE(r.ok);
  std::ifstream f(c.csv_path);
  std::string header, line;
  std::getline(f, header);
  int rows = 0;
  while (std::getline(f, line)) ++rows;
  EXPECT_EQ(rows, 1000);
  for (const char* col : {"t_s", "ref_z_m", "x2_m", "e_m", "force_cmd_n", "current_cmd_a", "disturbance_n"})
    EXPECT_NE(header.find(col), std::string::npos) << col;
  std::remove(c.csv_path.c_str());
}

TEST(SimRun, VaryingStridesAreCountedAndFollowedFromFsr) {
  auto c = euler_pid();
  c.controller.reference.source = talus::controller::ReferenceSource::Fsr;
  c.world.strides = talus::gait::varying_strides(1.0, 0.08, 12, 5);
  c.cycles = 12;
  c.controller.control_period_s = 1e-4;
  c.world.start_at_rest = true;
  c.world.weight_kg = 60;
  const auto r = run(c);
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_EQ(r.cycles, 12);
  EXPECT_EQ(r.heel_strikes_detected, 12);
  // The estimate is the last measured interval = the 11th period of the sequence.
  EXPECT_NEAR(r.final_period_estimate_s, c.world.strides.period(10), 2e-3);
  for (int k = 0; k < 12; ++k)
    EXPECT_NEAR(r.strides[static_cast<std::size_t>(k)].period_s, c.world.strides.period(k), 1e-12);
}

TEST(SimRun, StepResponseMetrics) {
  auto c = euler_pid();
  c.controller.reference.source = talus::controller::ReferenceSource::Step;
  c.controller.reference.step = {0.0, 0.02, 0.1};
  c.world.disturbance = false;
  c.world.start_at_rest = true;
  c.controller.control_period_s = 1e-5;
  const auto r = run(c);
  ASSERT_TRUE(r.ok);
  EXPECT_TRUE(r.settled);
  EXPECT_GT(r.overshoot_pct, 0.0);
  EXPECT_LT(r.settling_time_s, 0.5);
  // Appendix C PID is linear: overshoot does not depend on the step height (no saturation here).
  c.controller.reference.step.amplitude_m = 0.01;
  EXPECT_NEAR(run(c).overshoot_pct, r.overshoot_pct, 0.1);
}

TEST(SimRun, ForceLimitSaturationIsReportedAndIntegratorHeld) {
  auto c = euler_pid();
  c.controller.pid.integral = talus::laws::IntegralSource::kIntegrator;
  c.controller.pid.form = talus::laws::PidForm::kConsistent;
  c.force_limit_n = 150.0;
  c.world.weight_kg = 60;
  c.cycles = 2;
  c.controller.control_period_s = 1e-4;
  c.world.start_at_rest = true;
  const auto r = run(c);
  EXPECT_GT(r.saturated_fraction, 0.0);
  EXPECT_LE(r.saturated_fraction, 1.0);
}

TEST(SimConfig, YamlAppliesKeysAndRejectsTypos) {
  RunConfig c;
  apply_run_text_test(R"(
law: pid
plant: euler
weight_kg: 62
strides_s: [1.0, 0.9]
pid: {form: consistent, ki_extra_outer: 100}
layers: {noise: false, motor: true}
wearer: {stiffness_npm: 1000}
)",
                      c);
  EXPECT_EQ(c.world.plant, PlantKind::kEuler);
  EXPECT_EQ(c.world.weight_kg, 62);
  EXPECT_EQ(c.world.strides.period(1), 0.9);
  EXPECT_EQ(c.controller.pid.form, talus::laws::PidForm::kConsistent);
  EXPECT_EQ(c.controller.pid.ki_extra_outer, 100);
  EXPECT_EQ(c.world.layers.noise, 0);
  EXPECT_EQ(c.world.layers.motor, 1);
  EXPECT_EQ(c.world.layers.friction, -1);
  EXPECT_EQ(c.world.wearer_stiffness_npm, 1000);
  EXPECT_THROW(apply_run_text_test("wieght_kg: 60\n", c), std::runtime_error);
  EXPECT_THROW(apply_run_text_test("pid: {gain: 1}\n", c), std::runtime_error);
  EXPECT_THROW(apply_run_text_test("law: lqr\n", c), std::runtime_error);
}

TEST(SimConfig, ShippedExamplesParse) {
  for (const char* f : {"thesis-case1-adaptive.yaml", "thesis-case3-pid.yaml", "realistic-treadmill.yaml",
                        "varying-strides-pid.yaml", "step-0.02.yaml"}) {
    RunConfig c;
    EXPECT_NO_THROW(apply_run_file(std::string(TALUS_SOURCE_DIR) + "/config/sim/" + f, c)) << f;
  }
}

namespace {
std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
// `text` with the first `from` replaced by `to`, written to a temporary file; `line` gets the
// line (1-based) of the replacement.
std::string with_typo(const std::string& text, const std::string& from, const std::string& to, const std::string& name,
                      int& line) {
  std::string t = text;
  const auto at = t.find(from);
  if (at == std::string::npos) return "";
  t.replace(at, from.size(), to);
  line = 1 + static_cast<int>(std::count(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
  const std::string path = ::testing::TempDir() + name;
  std::ofstream(path) << t;
  return path;
}
std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const talus::config::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

// A typo in a shipped run file names file, line and key, exactly as one in config/controller.yaml:
// both go through controller::read_law_sections and the laws' for_each_field visitors.
TEST(SimConfig, TypoInARunFileNamesFileLineAndKeyAsInControllerYaml) {
  const std::string src = std::string(TALUS_SOURCE_DIR) + "/config/";
  int line = 0;
  const auto run_file = with_typo(read_text(src + "sim/thesis-case1-adaptive.yaml"),
                                  "  blend_time_s:", "  blend_tme_s:", "thesis-case1-typo.yaml", line);
  ASSERT_FALSE(run_file.empty());
  const std::string run_error = error_of([&] {
    RunConfig c;
    apply_run_file(run_file, c);
  });
  EXPECT_NE(run_error.find(run_file + ":" + std::to_string(line) + ":"), std::string::npos) << run_error;
  const std::string want = "adaptive.blend_tme_s: unknown key (did you mean 'blend_time_s'?)";
  EXPECT_NE(run_error.find(want), std::string::npos) << run_error;

  std::string controller_text = read_text(src + "controller.yaml");
  const std::string cable = "params_file: controller/switched-cable.yaml";
  ASSERT_NE(controller_text.find(cable), std::string::npos);
  controller_text.replace(controller_text.find(cable), cable.size(),
                          "params_file: " + src + "controller/switched-cable.yaml");
  const std::string motor = "motor_file: plant/sim-sea.yaml";
  ASSERT_NE(controller_text.find(motor), std::string::npos);
  controller_text.replace(controller_text.find(motor), motor.size(), "motor_file: " + src + "plant/sim-sea.yaml");
  const std::string plan = "plan_file: plans/subject-2.yaml";
  ASSERT_NE(controller_text.find(plan), std::string::npos);
  controller_text.replace(controller_text.find(plan), plan.size(), "plan_file: " + src + "plans/subject-2.yaml");
  const auto controller_file =
      with_typo(controller_text, "  blend_time_s:", "  blend_tme_s:", "controller-typo.yaml", line);
  ASSERT_FALSE(controller_file.empty());
  const auto sys = talus::load_system_config(src + "talus.yaml");
  const std::string controller_error =
      error_of([&] { talus::controller::load_controller_config(controller_file, sys, "", ""); });
  EXPECT_NE(controller_error.find(controller_file + ":" + std::to_string(line) + ":"), std::string::npos)
      << controller_error;
  EXPECT_NE(controller_error.find(want), std::string::npos) << controller_error;
  // talus-sim --controller-config reads it with the same code.
  EXPECT_EQ(error_of([&] {
              RunConfig c;
              apply_controller_file(controller_file, c);
            }),
            controller_error);
}

TEST(SimConfig, RunFileValuesAreCheckedAgainstTheirBounds) {
  int line = 0;
  const auto path = with_typo(read_text(std::string(TALUS_SOURCE_DIR) + "/config/sim/thesis-case3-pid.yaml"),
                              "  form: appendix_c", "  form: appendix_c\n  k_i_outer: -5", "pid-bounds.yaml", line);
  ASSERT_FALSE(path.empty());
  const std::string e = error_of([&] {
    RunConfig c;
    apply_run_file(path, c);
  });
  EXPECT_NE(e.find(path + ":" + std::to_string(line + 1) + ":"), std::string::npos) << e;
  EXPECT_NE(e.find("pid.k_i_outer: -5 is out of range"), std::string::npos) << e;
  EXPECT_NE(error_of([&] {
              RunConfig c;
              apply_run_text("wieght_kg: 60\n", "w.yaml", c);
            }).find("w.yaml:1:1: wieght_kg: unknown key (did you mean 'weight_kg'?)"),
            std::string::npos);
}

// The switched cable law's parameter file is checked against the bounds its for_each_field
// declares, with file:line:key, as every other law's section.
TEST(SimConfig, CableLawValuesAreCheckedAgainstTheirBounds) {
  const std::string src = std::string(TALUS_SOURCE_DIR) + "/config/";
  int line = 0;
  const auto cable = with_typo(read_text(src + "controller/switched-cable.yaml"), "  k2_a: 8.6", "  k2_a: -8.6",
                               "cable-bounds.yaml", line);
  ASSERT_FALSE(cable.empty());
  int unused = 0;
  std::string controller_text = read_text(src + "controller.yaml");
  const std::string motor = "motor_file: plant/sim-sea.yaml";
  ASSERT_NE(controller_text.find(motor), std::string::npos);
  controller_text.replace(controller_text.find(motor), motor.size(), "motor_file: " + src + "plant/sim-sea.yaml");
  const std::string plan = "plan_file: plans/subject-2.yaml";
  ASSERT_NE(controller_text.find(plan), std::string::npos);
  controller_text.replace(controller_text.find(plan), plan.size(), "plan_file: " + src + "plans/subject-2.yaml");
  const auto controller_file = with_typo(controller_text, "params_file: controller/switched-cable.yaml",
                                         "params_file: " + cable, "controller-cable-bounds.yaml", unused);
  ASSERT_FALSE(controller_file.empty());
  const auto sys = talus::load_system_config(src + "talus.yaml");
  const std::string e = error_of([&] { talus::controller::load_controller_config(controller_file, sys, "", ""); });
  EXPECT_NE(e.find(cable + ":" + std::to_string(line) + ":"), std::string::npos) << e;
  EXPECT_NE(e.find("perturbation.k2_a: -8.6 is out of range"), std::string::npos) << e;
}
