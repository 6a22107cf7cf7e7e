#pragma once
// Thesis Table 6.1 (simulation cases) -> Table 7.1 (norms), and Table 7.2 (step responses).
#include <array>
#include <functional>
#include <string>
#include <vector>

#include "talus/simrun/run.hpp"
#include "talus/simrun/tracking_floor.hpp"

namespace talus::simrun {

struct Table61Case {
  int number;
  double weight_kg;
  double stride_s;
  int q;
};
// Table 6.1.
inline constexpr std::array<Table61Case, 8> kTable61{{{1, 80, 1.0, 1},
                                                      {2, 60, 1.0, 1},
                                                      {3, 80, 0.7, 1},
                                                      {4, 60, 0.7, 1},
                                                      {5, 80, 1.0, 2},
                                                      {6, 60, 1.0, 2},
                                                      {7, 80, 0.7, 2},
                                                      {8, 60, 0.7, 2}}};

// Table 7.1 (cases 5-8 "exactly the same" as 1-4): 2-norm [m], max-norm [m].
struct ThesisNorms {
  double adaptive_norm2, pid_norm2, adaptive_norminf_m, pid_norminf_m;
};
ThesisNorms thesis_table71(int case_number);

struct LawNorms {
  bool computed = false;  // false until the case has run
  bool ok = false;
  std::string failure;
  double norm2 = 0.0, norm2_last_cycle = 0.0, norminf_m = 0.0, rms_m = 0.0, max_force_n = 0.0;
};

struct Table71Row {
  Table61Case c;
  LawNorms adaptive, pid;
  ThesisNorms thesis;
};

struct TableOptions {
  PlantKind plant = PlantKind::kThesis;
  double dt_s = 1e-5;                      // Appendix C
  int cycles = 3;                          // Sec. 6.1
  bool thesis_printed_derivatives = true;  // as Appendix C (exact d/dt: false)
  laws::PidForm pid_form = laws::PidForm::kAppendixC;
  double adaptive_blend_time_s = 0.0;   // thesis start: all states 0 (Appendix C lines 62-80)
  double adaptive_force_fault_n = 1e9;  // the thesis simulation has no actuator limit; its start
                                        // transient asks for ~35 kN for a few ms
  std::vector<int> cases{1, 2, 3, 4, 5, 6, 7, 8};
  int threads = 2;
  bool progress = false;
};

// The RunConfig used for one case and law (exposed so tests and the CLI use the same setup).
RunConfig table61_config(const Table61Case& c, msg::ControlLaw law, const TableOptions& o);
std::vector<Table71Row> run_table71(const TableOptions& o);

// Table 7.2: step amplitudes and thesis values.
struct ThesisStep {
  double amplitude_m, adaptive_overshoot_pct, pid_overshoot_pct, adaptive_settling_s, pid_settling_s;
};
inline constexpr std::array<ThesisStep, 3> kTable72{
    {{0.01, 13.2, 27.4, 0.128, 0.195}, {0.02, 7.0, 14.8, 0.166, 0.192}, {0.03, 4.9, 9.8, 0.155, 0.227}}};
struct StepRow {
  ThesisStep thesis;
  RunResult adaptive, pid;
  bool adaptive_computed = false;
};
RunConfig table72_config(double amplitude_m, msg::ControlLaw law, const RunConfig& base);
std::vector<StepRow> run_table72(const RunConfig& base, int threads, bool progress);

// Runs jobs on at most `threads` worker threads (results in job order).
void parallel_for(int n_jobs, int threads, const std::function<void(int)>& job);

}  // namespace talus::simrun

namespace talus::simrun {

// Table 7.3 (thesis §6.2, §7): three subjects in the orthosis on a treadmill at 1.7 km/h
// (0.67 Hz stride), 30 consecutive strides, RMS error of each law; Fig. 7.6: subject 2 at 0.6, 0.8
// and 1.0 Hz. Here on the realistic plant with the wearer layer, the product's law configuration.
struct Table73Subject {
  int number;
  double weight_kg;
  double thesis_adaptive_rms_m, thesis_pid_rms_m;
};
inline constexpr std::array<Table73Subject, 3> kTable73{
    {{1, 68.0, 0.87e-3, 2.3e-3}, {2, 58.0, 0.89e-3, 1.92e-3}, {3, 56.0, 0.84e-3, 1.95e-3}}};

// The headroom plan's share of the limits and its Fourier terms (Table73Options::headroom_*; 0.78: the largest
// share, of 0.77-0.80, with all three subjects under 5 % saturated once settled).
inline constexpr double kHeadroomFill = 0.78;
inline constexpr int kHeadroomHarmonics = 16;

struct Table73Options {
  RunConfig base;                               // law configuration (controller.yaml) and world; plant etc. set below
  double stride_hz = 0.67;                      // thesis §6.2: 1.7 km/h
  double stride_cv = 0.0;                       // stride-to-stride variation (coefficient of variation)
  int strides = 30;                             // thesis: 30 consecutive gait cycles
  int warmup_strides = 2;                       // thesis §6.2: "after two heel strikes the system adapts itself"
  std::vector<double> sweep_hz{0.6, 0.8, 1.0};  // Fig. 7.6
  int sweep_subject = 2;
  std::vector<int> subjects{1, 2, 3};
  bool floor = true;  // the tracking floor of each row (issue 18 item 3), at the mean stride period
  FloorOptions floor_options{};
  // Both laws also run with the row's stride plan (stride_plan.hpp; make_stride_plan on plan_fill of
  // the limits, its heel offset as plan_harmonics Fourier terms). 0 = not run. The runs on the
  // reference never use a plan (controller.yaml's plan_file is for one subject).
  double plan_fill = 1.0;
  int plan_harmonics = 30;
  // And again with a plan that leaves the laws headroom (docs/controllers.md, "Where the laws saturate"):
  // on headroom_fill of the limits, its offset and the adaptive phase model on headroom_harmonics Fourier
  // terms (the heel force then resolves the heel strike). 0 = not run.
  double headroom_fill = kHeadroomFill;
  int headroom_harmonics = kHeadroomHarmonics;
  int threads = 2;
  bool progress = false;
};

// The stride plan of one row's world (make_stride_plan on plan_fill of the limits). Throws
// std::invalid_argument with the floor's reason when the world has none.
controller::StridePlanFile table73_stride_plan(const Table73Options& o, double weight_kg, double stride_hz);
// The same on `fill` of the limits with its offset as `harmonics` terms (the headroom plan).
controller::StridePlanFile table73_stride_plan(const Table73Options& o, double weight_kg, double stride_hz, double fill,
                                               int harmonics);

struct LawRms {
  bool ok = false;
  std::string failure;
  double rms_m = 0.0, max_abs_m = 0.0, saturated_fraction = 0.0;  // against the original reference
  double rms_tracked_m = 0.0;  // against the shaped reference the law tracked (= rms_m without shaping)
  double rms_bound_m = 0.0;    // shaped - original: what the nut cannot follow within the limits
  double saturated_fraction_after_warmup = 0.0;
  std::array<double, 10> saturated_by_tenth{};  // RunResult's: where in the wearer's stride it saturated
  double rms_vs_gait_m = 0.0;                   // against the wearer's own gait (true phase)
  double phase_at_detection = 0.0;              // the reference's, learned by the end of the run
};
// Both laws again with the row's own stride plan (controller.yaml reference.plan_file made for that
// subject and stride by make_stride_plan), unless Table73Options::plan_fill is 0.
struct PlannedLaws {
  bool computed = false;
  std::string error;  // why the row has no plan (its world has no floor)
  double limit_fill = 0.0, rms_vs_reference_m = 0.0;
  int phase_harmonics = 0;  // the adaptive phase model's Fourier terms in these runs
  LawRms adaptive, pid;
  // The PID again, also feeding the plan's heel force forward (reference.plan_pid_heel_force): what the
  // thesis's PID does with the adaptive law's model of the load.
  LawRms pid_heel_force;
};
struct Table73Row {
  Table73Subject subject;
  LawRms adaptive, pid;           // on the reference (no stride plan)
  FloorResult floor{};            // empty (period 0) unless Table73Options::floor
  PlanFollowerResult follower{};  // following the floor's plan in the row's world (an oracle)
  PlannedLaws planned{};
  PlannedLaws headroom{};  // with the plan on Table73Options::headroom_fill of the limits
};
struct SweepRow {
  double stride_hz;
  LawRms adaptive, pid;
  FloorResult floor{};
  PlanFollowerResult follower{};
  PlannedLaws planned{};
  PlannedLaws headroom{};
};
struct Table73Result {
  std::vector<Table73Row> subjects;
  std::vector<SweepRow> sweep;
};

// The run for one subject weight, stride frequency and law, on the reference (no stride plan;
// exposed for tests and the CLI).
RunConfig table73_config(const Table73Options& o, double weight_kg, double stride_hz, msg::ControlLaw law);
// The world of a row at the mean stride period (constant strides): what its tracking floor solves.
world::SeaWorldParams table73_floor_world(const Table73Options& o, double weight_kg, double stride_hz);
Table73Result run_table73(const Table73Options& o);

}  // namespace talus::simrun
