// Table 7.3 / Fig. 7.6 on the realistic plant with the wearer (talus-sim --table 7.3): the setup,
// and what holds of the shipped configuration. The thesis's orderings (adaptive <= PID / 2; error
// rising with stride frequency) are checked where they hold and reported where they do not
// (docs/controllers.md, "Table 7.3"; /work numbers in the closing note). Short runs: 8 strides.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>

#include "sim_cli.hpp"
#include "stride_plan_file.hpp"
#include "talus/simrun/run_config.hpp"
#include "talus/simrun/tables.hpp"

using namespace talus::simrun;

namespace {
Table73Options short_options() {
  Table73Options o;
  apply_controller_file(std::string(TALUS_SOURCE_DIR) + "/config/controller.yaml", o.base);
  o.base.controller.reference.source = talus::controller::ReferenceSource::Fsr;
  o.base.world.grf_scale = 1.0;
  o.strides = 6;
  return o;
}
}  // namespace

TEST(Table73, SubjectsAreTheThesisThree) {
  EXPECT_EQ(kTable73[0].weight_kg, 68.0);
  EXPECT_EQ(kTable73[1].weight_kg, 58.0);
  EXPECT_EQ(kTable73[2].weight_kg, 56.0);
  const auto c = table73_config(short_options(), 58.0, 0.67, talus::msg::LAW_PID);
  EXPECT_EQ(c.world.plant, PlantKind::kRealistic);
  EXPECT_EQ(c.world.layers.wearer, 1);
  EXPECT_NEAR(c.world.strides.period(0), 1.0 / 0.67, 1e-12);
  EXPECT_EQ(c.cycles, 8);
  EXPECT_EQ(c.warmup_strides, 2);
}

TEST(Table73, BothLawsStableWithTenPercentStrideVariability) {
  // ±10 % stride variability (cv 0.05, clipped at 0.6-1.0 Hz): no fault, bounded, no growth.
  Table73Options o = short_options();
  o.stride_cv = 0.05;
  o.strides = 10;
  for (auto law : {talus::msg::LAW_ADAPTIVE_BACKSTEPPING, talus::msg::LAW_PID}) {
    const RunResult r = run(table73_config(o, 58.0, 0.67, law));
    ASSERT_TRUE(r.ok) << r.failure;
    EXPECT_LT(r.rms_m, 0.02);
    ASSERT_GE(r.strides.size(), 10u);
    const double first = r.strides[3].rms_m, last = r.strides.back().rms_m;
    EXPECT_LT(last, 2.0 * first + 1e-3) << "error grows";
  }
}

TEST(Table73, CliJsonHasThePromisedShape) {
  // One stride after one warm-up stride: the shape, not the numbers.
  const auto [status, out] = talus::testing::run_talus_sim(
      // One thread and a coarse floor: it runs beside tests that need the CPU on time.
      std::string("--table 7.3 --json --quiet --cycles 1 --warmup-strides 1 --threads 1 --floor-step 0.01 "
                  "--controller-config ") +
      TALUS_SOURCE_DIR + "/config/controller.yaml");
  ASSERT_EQ(status, 0) << out;
  const auto j = nlohmann::json::parse(out);
  ASSERT_EQ(j["subjects"].size(), 3u);
  EXPECT_EQ(j["subjects"][0]["subject"], 1);
  EXPECT_EQ(j["subjects"][0]["weight_kg"], 68);
  EXPECT_EQ(j["subjects"][2]["weight_kg"], 56);
  for (const auto& s : j["subjects"]) {
    for (const char* law : {"adaptive", "pid"}) {
      EXPECT_TRUE(s[law]["rms_m"].is_number());
      EXPECT_TRUE(s[law]["saturated_fraction"].is_number());
      EXPECT_TRUE(s[law]["saturated_fraction_after_warmup"].is_number());
      EXPECT_TRUE(s[law]["rms_shaped_m"].is_number());
      EXPECT_TRUE(s[law]["rms_bound_m"].is_number());
      EXPECT_TRUE(s[law]["rms_vs_gait_m"].is_number());
      EXPECT_TRUE(s[law]["phase_at_detection"].is_number());
      const auto& tenths = s[law]["saturated_by_tenth"];
      ASSERT_EQ(tenths.size(), 10u) << s[law].dump();
      double sum = 0.0;
      for (const auto& f : tenths) sum += f.get<double>();
      EXPECT_NEAR(sum, s[law]["saturated_fraction_after_warmup"].get<double>(), 1e-12) << law;
    }
    // The tracking floor: the best any controller could do, so below both laws.
    ASSERT_TRUE(s["floor"].is_object()) << s.dump();
    EXPECT_TRUE(s["floor"]["converged"].get<bool>());
    for (const char* k : {"rms_m", "max_abs_m", "shift_s", "rms_vs_gait_m", "rms_unsaturated_m", "limit_fraction"})
      EXPECT_TRUE(s["floor"][k].is_number()) << k;
    double at_limit = 0.0;
    for (const auto& f : s["floor"]["limit_by_tenth"]) at_limit += f.get<double>();
    EXPECT_NEAR(at_limit, s["floor"]["limit_fraction"].get<double>(), 1e-9);
    EXPECT_LT(s["floor"]["rms_m"].get<double>(), s["adaptive"]["rms_m"].get<double>());
    // Both plans: the subject's on all of the limits and the headroom plan.
    EXPECT_EQ(s["stride_plan"]["limit_fill"], 1.0);
    EXPECT_EQ(s["stride_plan_headroom"]["limit_fill"], kHeadroomFill);
    EXPECT_EQ(s["stride_plan_headroom"]["phase_model_harmonics"], 16);
    EXPECT_TRUE(s["stride_plan_headroom"]["adaptive"]["saturated_by_tenth"].is_array());
    EXPECT_TRUE(s["stride_plan"]["pid_heel_force"]["rms_m"].is_number());
    EXPECT_TRUE(s["stride_plan_headroom"]["pid_heel_force"]["saturated_by_tenth"].is_array());
    EXPECT_LT(s["floor"]["rms_m"].get<double>(), s["pid"]["rms_m"].get<double>());
  }
  EXPECT_EQ(j["subjects"][1]["thesis"]["adaptive_rms_m"], 0.89e-3);
  ASSERT_EQ(j["sweep"].size(), 3u);
  EXPECT_EQ(j["sweep"][0]["stride_hz"], 0.6);
  EXPECT_TRUE(j["sweep"][2]["adaptive"]["rms_m"].is_number());
  EXPECT_TRUE(j["sweep"][2]["floor"]["rms_m"].is_number());
  EXPECT_TRUE(j["settings"]["shaping"]["enabled"].is_boolean());
  EXPECT_TRUE(j["settings"]["calibrate_phase"].is_boolean());
}

TEST(Table73, AHeadroomFillTheFloorCannotSolveIsRefusedByName) {
  // 0 skips the headroom runs; between 0 and 5 % of the limits there is no plan to make.
  const std::string cmd = std::string(TALUS_BIN_DIR) + "/talus-sim --table 7.3 --quiet --headroom-fill 0.01 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  ASSERT_NE(p, nullptr);
  std::string out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  EXPECT_NE(pclose(p), 0);
  EXPECT_NE(out.find("--headroom-fill"), std::string::npos) << out;
  EXPECT_NE(out.find("must be 0 or in [0.05, 1], got 0.01"), std::string::npos) << out;
}

TEST(Table73, ARowWithoutAFloorSaysWhyAndTheTableStillPrints) {
  // The motor layer off: no current limit, so no floor; the laws' rows are still reported.
  const auto [status, out] = talus::testing::run_talus_sim(
      std::string("--table 7.3 --json --quiet --cycles 1 --warmup-strides 1 --threads 1 --layer motor=0 "
                  "--controller-config ") +
      TALUS_SOURCE_DIR + "/config/controller.yaml");
  ASSERT_EQ(status, 0) << out;
  const auto j = nlohmann::json::parse(out);
  for (const auto& s : j["subjects"]) {
    EXPECT_TRUE(s["adaptive"]["rms_m"].is_number());
    ASSERT_TRUE(s["floor"].contains("error")) << s["floor"].dump();
    EXPECT_NE(s["floor"]["error"].get<std::string>().find("motor and screw layers"), std::string::npos);
  }
}

TEST(Table73, TheLawsSaturateAtHeelStrikeAndPushOff) {
  // Where the 5 % saturation target is missed (docs/controllers.md, "Where the laws saturate"): for
  // subject 2 on the reference (shipped gains) both laws saturate in the tenth after the heel strike
  // and around push-off (40-70 % of the stride), not in mid-stance or swing.
  const Table73Options o = short_options();
  for (auto law : {talus::msg::LAW_ADAPTIVE_BACKSTEPPING, talus::msg::LAW_PID}) {
    const RunResult r = run(table73_config(o, 58.0, 0.67, law));
    ASSERT_TRUE(r.ok) << r.failure;
    double sum = 0.0;
    for (const double f : r.saturated_by_tenth) sum += f;
    EXPECT_NEAR(sum, r.saturated_fraction_after_warmup, 1e-12);
    const auto& t = r.saturated_by_tenth;
    std::printf(
        "%s: saturated %.1f %%, heel strike (0-10 %%) %.1f, push-off (40-70 %%) %.1f, mid-stance "
        "(20-40 %%) %.1f\n",
        law == talus::msg::LAW_PID ? "PID" : "adaptive", 100 * sum, 100 * t[0], 100 * (t[4] + t[5] + t[6]),
        100 * (t[2] + t[3]));
    EXPECT_GT(t[0], 0.02);
    EXPECT_GT(t[0] + t[4] + t[5] + t[6], 0.7 * sum);
    EXPECT_LT(t[2] + t[3], 0.005);
  }
}

TEST(Table73, ShapingLimitsComeFromThePlantFileAndController) {
  const Table73Options o = short_options();
  auto c = o.base.controller;
  c.reference.shaping.enabled = true;
  const auto p = talus::controller::shaping_params(c);
  ASSERT_TRUE(p.actuator.complete());
  EXPECT_EQ(p.actuator.bus_voltage_v, 24.0);             // config/plant/sim-sea.yaml realistic.plant.drive
  EXPECT_EQ(p.actuator.terminal_resistance_ohm, 0.317);  // realistic.plant.motor
  EXPECT_EQ(p.actuator.current_limit_a, c.actuator.current_limit_a);
  EXPECT_NEAR(p.actuator.moving_mass_kg, c.model.plant.m1_kg + c.model.reflected_mass_kg, 1e-12);
}

TEST(Table73, ShapedReferenceKeepsPidSaturationUnderFivePercent) {
  // Subject 2, 0.67 Hz, PID: the unshaped reference saturates ~17 % of the stride (push-off); on
  // the shaped one <= 5 %. The shaped reference's own deviation is > 0 and the error against it
  // is what the law is judged on; against the original the heel does worse (docs).
  Table73Options o = short_options();
  RunConfig plain = table73_config(o, 58.0, 0.67, talus::msg::LAW_PID);
  plain.controller.reference.shaping.enabled = false;
  // Measured on the sensor-timed reference: with the learned phase the wearer's push-off comes
  // earlier and the shaped PID saturates 9 % (docs, "Learned phase at detection").
  plain.controller.reference.gait.calibration.enabled = false;
  RunConfig shaped = plain;
  shaped.controller.reference.shaping.enabled = true;
  const RunResult a = run(plain), b = run(shaped);
  ASSERT_TRUE(a.ok) << a.failure;
  ASSERT_TRUE(b.ok) << b.failure;
  std::printf("saturated %.1f %% -> %.1f %%, RMS %.2f -> %.2f mm (vs shaped %.2f, bound %.2f)\n",
              100 * a.saturated_fraction_after_warmup, 100 * b.saturated_fraction_after_warmup, a.rms_m * 1e3,
              b.rms_m * 1e3, b.rms_tracked_m * 1e3, b.rms_bound_m * 1e3);
  EXPECT_GT(a.saturated_fraction_after_warmup, 0.10);
  EXPECT_LE(b.saturated_fraction_after_warmup, 0.05);
  EXPECT_EQ(a.rms_bound_m, 0.0);
  EXPECT_EQ(a.rms_tracked_m, a.rms_m);
  EXPECT_GT(b.rms_bound_m, 0.001);
  EXPECT_LT(b.rms_bound_m, b.rms_m);
}

TEST(Table73, RobustAdaptationOnBetterThanOff) {
  // Subject 2, 0.67 Hz: gamma 1e-11 with projection and anti-windup against gamma = 0 (the shipped
  // observer-only law). Without the anti-windup the same gamma faults (the estimate learns the
  // saturation; docs/controllers-adaptive.md "Robust adaptation").
  Table73Options o = short_options();
  RunConfig off = table73_config(o, 58.0, 0.67, talus::msg::LAW_ADAPTIVE_BACKSTEPPING);
  off.controller.adaptive.gains.gamma = 0.0;
  RunConfig on = off;
  on.controller.adaptive.gains.gamma = 1e-11;
  on.controller.adaptive.gains.theta_bound_relative = 1.0;
  on.controller.adaptive.gains.freeze_on_saturation = true;
  const RunResult a = run(off), b = run(on);
  ASSERT_TRUE(a.ok) << a.failure;
  ASSERT_TRUE(b.ok) << b.failure;
  std::printf("adaptation off %.2f mm, on %.2f mm\n", a.rms_m * 1e3, b.rms_m * 1e3);
  // Measured over these 6 strides: 3.61 against 2.98 mm (-17 %). Since the learned phase takes its first
  // stride's lead whole the law without adaptation starts better timed too, so the margin is less than
  // the 20 % this asserted before. Over Table 7.3's 30 strides the margin is in docs/controllers.md.
  EXPECT_LT(b.rms_m, 0.9 * a.rms_m);
}

TEST(Table73, PhaseModelMakesTheAdaptiveLawBeatThePid) {
  // Subject 2, 0.67 Hz, shipped controller.yaml (phase model J 8, rate 0.1, leakage 0.1; the learned
  // phase at detection): against the same law without the phase model and against the PID (shipped
  // gains), 20 strides after 2 (the phase model and the phase both learn over the first ~10). Not
  // the thesis's "<= PID / 2" (docs/controllers-adaptive.md, "Phase-harmonic disturbance model"):
  // the ordering.
  Table73Options o = short_options();
  o.strides = 20;
  ASSERT_EQ(o.base.controller.adaptive.phase_model.harmonics, 8);
  const RunConfig on = table73_config(o, 58.0, 0.67, talus::msg::LAW_ADAPTIVE_BACKSTEPPING);
  RunConfig off = on;
  off.controller.adaptive.phase_model.harmonics = 0;
  const RunConfig pid = table73_config(o, 58.0, 0.67, talus::msg::LAW_PID);
  const RunResult a = run(on), b = run(off), c = run(pid);
  ASSERT_TRUE(a.ok) << a.failure;
  ASSERT_TRUE(b.ok) << b.failure;
  ASSERT_TRUE(c.ok) << c.failure;
  std::printf("adaptive with the phase model %.2f mm, without %.2f mm, PID %.2f mm\n", a.rms_m * 1e3, b.rms_m * 1e3,
              c.rms_m * 1e3);
  EXPECT_LT(a.rms_m, 0.95 * b.rms_m);
  EXPECT_LT(a.rms_m, 0.95 * c.rms_m);
}

TEST(Table73, StrikeLockedPhaseModelGainsUnderStrideVariability) {
  // Subject 1, cv 0.05 (+-10 %), 30 strides after 2: the shipped strike-locked phase against the
  // reference's wrapped phase (docs/controllers-adaptive.md, "Stride variability").
  // 1. What it was built for: the sensor-timed reference on the last stride's period (thesis Fig.
  //    B.7), where the wrapped phase wraps before a longer stride's strike. Measured 4.47 mm against
  //    5.14 mm (talus-sim --table 7.3 --stride-cv 0.05, session 24).
  // 2. Shipped, with the learned phase at detection and the smoothed period: no loss (below).
  Table73Options o = short_options();
  o.strides = 30;
  o.stride_cv = 0.05;
  ASSERT_TRUE(o.base.controller.adaptive.phase_model.strike_phase);
  const auto compare = [&](const Table73Options& opt, const char* what) {
    const RunConfig locked = table73_config(opt, 68.0, 0.67, talus::msg::LAW_ADAPTIVE_BACKSTEPPING);
    RunConfig wrapped = locked;
    wrapped.controller.adaptive.phase_model.strike_phase = false;
    const RunResult a = run(locked), b = run(wrapped);
    EXPECT_TRUE(a.ok) << a.failure;
    EXPECT_TRUE(b.ok) << b.failure;
    std::printf("cv 0.05, subject 1, %s: strike-locked phase %.2f mm, wrapped phase %.2f mm\n", what, a.rms_m * 1e3,
                b.rms_m * 1e3);
    return a.rms_m / b.rms_m;
  };
  Table73Options sensor_timed = o;
  sensor_timed.base.controller.reference.gait.calibration.enabled = false;
  sensor_timed.base.controller.reference.gait.stride.smoothing = 1.0;
  EXPECT_LT(compare(sensor_timed, "sensor-timed reference, last period"), 0.93);
  // Level since the phase model skips the strides after which the learned phase moved (3.70 against
  // 3.69 mm, measured): within 1 %.
  EXPECT_LT(compare(o, "shipped"), 1.01);
}

TEST(Table73, LearnedPhaseAtDetectionPutsTheHeelOnTheWearersGait) {
  // Subject 2, 0.67 Hz, 20 strides after 2, both laws: the shipped learned phase at detection
  // against the sensor-timed reference (phase 0 at the arch FSR's strike). The world's arch sensor
  // fires ~5.6 % into the stride (docs/controllers-adaptive.md, "Learned phase at detection").
  // Both errors must fall: against the reference, and against the wearer's own gait (the healthy
  // trajectory at the true phase), so the heel is not only closer to a moved target. Both laws must
  // learn the same phase: it is the subject's, not the law's.
  Table73Options o = short_options();
  o.strides = 20;
  ASSERT_TRUE(o.base.controller.reference.gait.calibration.enabled);
  double learned[2] = {0, 0};
  int k = 0;
  for (auto law : {talus::msg::LAW_ADAPTIVE_BACKSTEPPING, talus::msg::LAW_PID}) {
    const RunConfig on = table73_config(o, 58.0, 0.67, law);
    RunConfig off = on;
    off.controller.reference.gait.calibration.enabled = false;
    const RunResult a = run(on), b = run(off);
    ASSERT_TRUE(a.ok) << a.failure;
    ASSERT_TRUE(b.ok) << b.failure;
    std::printf("%s: learned phase %.3f: RMS %.2f mm, vs the wearer's gait %.2f mm; sensor-timed: %.2f / %.2f mm\n",
                law == talus::msg::LAW_PID ? "PID" : "adaptive", a.phase_at_detection, a.rms_m * 1e3,
                a.rms_vs_gait_m * 1e3, b.rms_m * 1e3, b.rms_vs_gait_m * 1e3);
    EXPECT_LT(a.rms_m, 0.8 * b.rms_m);
    EXPECT_LT(a.rms_vs_gait_m, 0.6 * b.rms_vs_gait_m);
    EXPECT_EQ(b.phase_at_detection, 0.0);
    learned[k++] = a.phase_at_detection;
  }
  EXPECT_GT(learned[0], 0.03);
  EXPECT_LT(learned[0], 0.07);
  EXPECT_NEAR(learned[0], learned[1], 0.01);
}

TEST(DemoWorld, ShippedRigWalksTheDefaultSubjectAsTable73Does) {
  // ./talus demo's world offline (bridge.yaml + controller.yaml, as talus-sim --rig): Table 7.3's
  // subject 2 (58 kg, 0.67 Hz, the wearer layer on, grf 1 in the heel window) with the shipped
  // adaptive law and the subject's stride plan. 60 s from rest: 2.54 mm RMS (the first stride, before
  // the first strike, reaches 41 mm; over DDS `./talus demo --duration 60` gave 2.41 mm). Before the
  // plan 3.15 mm; the orthosis-alone world the demo ran before that gave 5.27 mm over 20 s.
  const auto [status, out] = talus::testing::run_talus_sim(std::string("--rig --config-dir ") + TALUS_SOURCE_DIR +
                                                           "/config --duration 60 --json --quiet");
  ASSERT_EQ(status, 0) << out;
  const auto j = nlohmann::json::parse(out);
  const auto& t = j.contains("tracking") ? j["tracking"] : j;
  ASSERT_TRUE(t["ok"].get<bool>()) << out;
  const double rms_mm = t["heel_error_mm"]["rms"].get<double>();
  std::printf("demo world: heel error %.2f mm RMS, max %.1f mm, %d strides\n", rms_mm,
              t["heel_error_mm"]["max"].get<double>(), t["strides"].get<int>());
  EXPECT_EQ(t["strides"].get<int>(), 41) << "60 s of 1.4925 s strides: the bridge walks the default subject";
  // With the subject's stride plan 2.54 mm (session 30); without it (plan_file: "") 3.16 mm.
  EXPECT_LE(rms_mm, 3.0);
}

TEST(Table73, StridePlanHalvesTheAdaptiveErrorAndKeepsItWithinTwiceTheThesis) {
  // Subject 2, 0.67 Hz, 20 strides after 2, both laws on the reference and with the subject's stride
  // plan (docs/controllers.md, "The stride plan"; talus-sim --table 7.3 reports all three subjects).
  // Measured (30 strides): adaptive 2.28 -> 1.45 mm, PID 2.81 -> 2.53 mm; the adaptive law then
  // tracks within 2x the thesis's 0.89 mm.
  Table73Options o = short_options();
  o.strides = 20;
  o.floor_options.step_s = 0.004;  // a coarser plan: the ordering, not the last 0.1 mm
  const auto plan = table73_stride_plan(o, 58.0, 0.67);
  ASSERT_TRUE(plan.heel.enabled);
  ASSERT_EQ(plan.heel_force_mps2.size(), 33u);
  double r[2][2] = {};
  int k = 0;
  for (auto law : {talus::msg::LAW_ADAPTIVE_BACKSTEPPING, talus::msg::LAW_PID}) {
    const RunConfig off = table73_config(o, 58.0, 0.67, law);
    EXPECT_FALSE(off.controller.reference.plan.enabled) << "table73_config is the run on the reference";
    RunConfig on = off;
    on.controller.reference.plan = plan.heel;
    on.controller.reference.plan_heel_force_mps2 = plan.heel_force_mps2;
    const RunResult a = run(off), b = run(on);
    ASSERT_TRUE(a.ok) << a.failure;
    ASSERT_TRUE(b.ok) << b.failure;
    std::printf("%s: on the reference %.2f mm (%.1f %% saturated), with the stride plan %.2f mm (%.1f %%)\n",
                law == talus::msg::LAW_PID ? "PID" : "adaptive", a.rms_m * 1e3, 100 * a.saturated_fraction_after_warmup,
                b.rms_m * 1e3, 100 * b.saturated_fraction_after_warmup);
    r[k][0] = a.rms_m;
    r[k][1] = b.rms_m;
    ++k;
  }
  EXPECT_LT(r[0][1], 0.75 * r[0][0]) << "the plan helps the adaptive law";
  EXPECT_LT(r[1][1], r[1][0]) << "and the PID";
  EXPECT_LT(r[0][1], 2.0 * kTable73[1].thesis_adaptive_rms_m);
  EXPECT_LT(r[0][1], 0.7 * r[1][1]) << "adaptive against PID, both with the plan";
}

namespace {
// Once settled: 10 strides after 10 (the learned phase has settled, the plan's offset applies).
Table73Options settled_options() {
  Table73Options o = short_options();
  o.warmup_strides = 10;
  o.strides = 10;
  return o;
}
talus::controller::StridePlanFile shipped_headroom_plan() {
  return talus::controller::load_stride_plan(std::string(TALUS_SOURCE_DIR) + "/config/plans/subject-2-headroom.yaml");
}
// One law on a 0.67 Hz row with a headroom plan (the phase model on the table's headroom terms);
// `pid_heel_force`: the PID also feeds the plan's heel force forward.
RunResult run_with_headroom_plan(const Table73Options& o, double weight_kg, talus::msg::ControlLaw law,
                                 const talus::controller::StridePlanFile& plan, bool pid_heel_force = false) {
  RunConfig c = table73_config(o, weight_kg, 0.67, law);
  c.controller.reference.plan = plan.heel;
  c.controller.reference.plan_heel_force_mps2 = plan.heel_force_mps2;
  c.controller.adaptive.phase_model.harmonics = o.headroom_harmonics;
  c.controller.reference.plan_pid_heel_force = pid_heel_force;
  return run(c);
}
}  // namespace

TEST(Table73, AHeadroomPlanKeepsTheAdaptiveLawUnderFivePercentSaturated) {
  // The three subjects with a headroom plan (78 % of the limits, 16 terms; subject 2's is the shipped
  // config/plans/subject-2-headroom.yaml) and the phase model on 16 terms, once settled (10 strides after
  // 10; docs/controllers.md, "Where the laws saturate, and a plan with headroom"). Measured over 20
  // strides: adaptive 1.47 / 1.58 / 1.60 mm at 4.8 / 3.7 / 3.7 % saturated, under 1 % at the heel strike;
  // the PID with the same plans 2.58 / 2.43 / 2.40 mm at 15-16 %, most of it at the heel strike, where it
  // learns of the ground load only from the error.
  const Table73Options o = settled_options();
  const auto shipped = shipped_headroom_plan();
  ASSERT_EQ(shipped.limit_fill, o.headroom_fill) << "the table's headroom plan is the shipped one";
  ASSERT_EQ(shipped.heel.harmonics, o.headroom_harmonics);
  for (const auto& subject : kTable73) {
    const auto plan = subject.weight_kg == shipped.weight_kg
                          ? shipped
                          : table73_stride_plan(o, subject.weight_kg, 0.67, o.headroom_fill, o.headroom_harmonics);
    RunResult r[2];
    int k = 0;
    for (auto law : {talus::msg::LAW_ADAPTIVE_BACKSTEPPING, talus::msg::LAW_PID}) {
      r[k] = run_with_headroom_plan(o, subject.weight_kg, law, plan);
      ASSERT_TRUE(r[k].ok) << r[k].failure;
      std::printf("subject %d, %s with the headroom plan: %.2f mm, %.1f %% saturated (%.1f at the heel strike)\n",
                  subject.number, law == talus::msg::LAW_PID ? "PID" : "adaptive", r[k].rms_m * 1e3,
                  100 * r[k].saturated_fraction_after_warmup, 100 * r[k].saturated_by_tenth[0]);
      ++k;
    }
    EXPECT_LE(r[0].saturated_fraction_after_warmup, 0.05) << "subject " << subject.number;
    EXPECT_LT(r[0].saturated_by_tenth[0], 0.01) << "subject " << subject.number;
    EXPECT_LT(r[0].rms_m, 2.0 * subject.thesis_adaptive_rms_m) << "subject " << subject.number;
    EXPECT_LT(r[0].rms_m, 0.7 * r[1].rms_m) << "subject " << subject.number;
    EXPECT_GT(r[1].saturated_by_tenth[0], 0.05) << "the PID's heel-strike saturation is not the plan's";
  }
}

TEST(Table73, GivenThePlansHeelForceThePidTracksAsTheAdaptiveLawDoes) {
  // Subject 2 with the headroom plan, once settled (10 strides after 10): the PID also feeding the
  // plan's heel force forward (reference.plan_pid_heel_force, KnownHeelForce) is no longer saturated at
  // the heel strike and tracks within 10 % of the adaptive law (docs/controllers.md, "The PID with the
  // plan's heel force"). Measured over 20 strides: PID + heel force 1.55 mm at 2.5 % saturated, adaptive
  // 1.58 mm at 3.7 %, the thesis's PID 2.43 mm at 15.1 %. So the adaptive law's lead over the PID on this
  // plant is its model of the load.
  const Table73Options o = settled_options();
  const auto plan = shipped_headroom_plan();
  RunResult r[3];
  for (int k = 0; k < 3; ++k) {
    r[k] = run_with_headroom_plan(o, 58.0, k == 0 ? talus::msg::LAW_ADAPTIVE_BACKSTEPPING : talus::msg::LAW_PID, plan,
                                  k == 2);
    ASSERT_TRUE(r[k].ok) << r[k].failure;
    std::printf("%s: %.2f mm, %.1f %% saturated (%.1f at the heel strike)\n",
                k == 0 ? "adaptive" : (k == 1 ? "PID" : "PID + heel force"), r[k].rms_m * 1e3,
                100 * r[k].saturated_fraction_after_warmup, 100 * r[k].saturated_by_tenth[0]);
  }
  EXPECT_LE(r[2].saturated_fraction_after_warmup, 0.05);
  EXPECT_LT(r[2].saturated_by_tenth[0], 0.01) << "the heel strike's load is known in advance";
  EXPECT_LT(r[2].rms_m, 2.0 * 0.89e-3);
  EXPECT_NEAR(r[2].rms_m / r[0].rms_m, 1.0, 0.1);
  EXPECT_GT(r[1].saturated_fraction_after_warmup, 0.10) << "without it the PID saturates (the thesis's PID)";
  EXPECT_LT(r[0].rms_m, 0.7 * r[1].rms_m);
}

TEST(Table73, StridePlanForAnotherCadenceIsNotApplied) {
  // A plan made for a 1.2 s stride, on the 1.49 s stride (25 % off, tolerance 10 %): the law runs on the
  // reference itself, to the bit (its heel force left out, as it is the phase model's start, not gated).
  Table73Options o = short_options();
  o.strides = 3;
  o.floor_options.step_s = 0.004;
  auto plan = table73_stride_plan(o, 58.0, 1.0 / 1.2);
  const RunConfig off = table73_config(o, 58.0, 0.67, talus::msg::LAW_ADAPTIVE_BACKSTEPPING);
  RunConfig on = off;
  on.controller.reference.plan = plan.heel;
  const RunResult a = run(off), b = run(on);
  ASSERT_TRUE(a.ok) << a.failure;
  ASSERT_TRUE(b.ok) << b.failure;
  EXPECT_EQ(a.rms_m, b.rms_m);
  EXPECT_EQ(b.rms_bound_m, 0.0);
  // The same plan on its own stride does apply.
  const RunConfig off12 = table73_config(o, 58.0, 1.0 / 1.2, talus::msg::LAW_ADAPTIVE_BACKSTEPPING);
  RunConfig on12 = off12;
  on12.controller.reference.plan = plan.heel;
  const RunResult c = run(on12);
  ASSERT_TRUE(c.ok) << c.failure;
  EXPECT_GT(c.rms_bound_m, 1e-4);
}

TEST(Table73, StridePlanWaitsForTheLearnedPhaseToSettle) {
  // At 1.0 Hz the strides are more than half saturated, so the learned phase at detection never
  // updates: the plan's heel offset, indexed by that phase, must not apply (the table's 1.0 Hz row:
  // "not engaged"). With the phase fixed instead (calibrate_phase off) the same plan does apply.
  Table73Options o = short_options();
  o.floor_options.step_s = 0.004;
  const auto plan = table73_stride_plan(o, 58.0, 1.0);
  RunConfig learned = table73_config(o, 58.0, 1.0, talus::msg::LAW_ADAPTIVE_BACKSTEPPING);
  ASSERT_TRUE(learned.controller.reference.gait.calibration.enabled);
  learned.controller.reference.plan = plan.heel;
  RunConfig fixed = learned;
  fixed.controller.reference.gait.calibration.enabled = false;
  const RunResult a = run(learned), b = run(fixed);
  ASSERT_TRUE(a.ok) << a.failure;
  ASSERT_TRUE(b.ok) << b.failure;
  std::printf("1.0 Hz: plan offset applied %.3f mm RMS with the learned phase, %.3f mm with a fixed phase\n",
              a.rms_bound_m * 1e3, b.rms_bound_m * 1e3);
  EXPECT_EQ(a.rms_bound_m, 0.0);
  EXPECT_GT(b.rms_bound_m, 1e-4);
}
