#include "talus/simrun/tables.hpp"

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <stdexcept>
#include <thread>

namespace talus::simrun {

ThesisNorms thesis_table71(int n) {
  static constexpr ThesisNorms kNorms[4] = {
      {0.48, 1.23, 0.007, 0.018}, {0.36, 0.92, 0.005, 0.013}, {0.42, 1.04, 0.007, 0.018}, {0.32, 0.78, 0.005, 0.014}};
  if (n < 1 || n > 8) throw std::out_of_range("Table 6.1 has cases 1..8");
  return kNorms[(n - 1) % 4];
}

void parallel_for(int n_jobs, int threads, const std::function<void(int)>& job) {
  threads = std::clamp(threads, 1, 2);  // the CI machine has 2 cores shared with others
  std::atomic<int> next{0};
  auto worker = [&] {
    for (int i = next++; i < n_jobs; i = next++) job(i);
  };
  std::vector<std::thread> pool;
  for (int k = 1; k < std::min(threads, n_jobs); ++k) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
}

RunConfig table61_config(const Table61Case& c, msg::ControlLaw law, const TableOptions& o) {
  RunConfig r;
  r.controller = thesis_controller(c.q);
  r.controller.law = law;
  r.controller.control_period_s = o.dt_s;
  r.controller.reference.printed_derivatives = o.thesis_printed_derivatives;
  r.controller.pid.form = o.pid_form;
  r.controller.adaptive.blend_time_s = o.adaptive_blend_time_s;
  r.controller.adaptive.force_fault_n = o.adaptive_force_fault_n;
  r.world.plant = o.plant;
  r.world.weight_kg = c.weight_kg;
  r.world.strides = gait::StrideSchedule::constant(c.stride_s);
  r.world.start_at_rest = false;  // Appendix C lines 62-74: all states 0
  r.cycles = o.cycles;
  r.label = "case " + std::to_string(c.number) + " " + controller::law_name(law);
  return r;
}

std::vector<Table71Row> run_table71(const TableOptions& o) {
  std::vector<Table71Row> rows;
  for (int n : o.cases) {
    const auto it = std::find_if(kTable61.begin(), kTable61.end(), [&](const auto& c) { return c.number == n; });
    if (it == kTable61.end()) throw std::out_of_range("no Table 6.1 case " + std::to_string(n));
    rows.push_back(Table71Row{*it, {}, {}, thesis_table71(n)});
  }
  const int jobs = static_cast<int>(rows.size()) * 2;
  parallel_for(jobs, o.threads, [&](int j) {
    auto& row = rows[static_cast<std::size_t>(j / 2)];
    const msg::ControlLaw law = j % 2 == 0 ? msg::LAW_ADAPTIVE_BACKSTEPPING : msg::LAW_PID;
    LawNorms& out = law == msg::LAW_ADAPTIVE_BACKSTEPPING ? row.adaptive : row.pid;
    const RunResult r = run(table61_config(row.c, law, o));
    out = LawNorms{true, r.ok, r.failure, r.norm2, r.norm2_last_cycle, r.norminf_m, r.rms_m, r.max_force_n};
    if (o.progress) {
      std::fprintf(stderr, "case %d %-8s norm2 %.3f  max %.2f mm  (%.1f s)%s\n", row.c.number,
                   controller::law_name(law), r.norm2, r.norminf_m * 1e3, r.wall_time_s, r.ok ? "" : "  FAILED");
    }
  });
  return rows;
}

RunConfig table72_config(double amplitude_m, msg::ControlLaw law, const RunConfig& base) {
  RunConfig r = base;
  r.controller.law = law;
  r.controller.reference.source = controller::ReferenceSource::Step;
  r.controller.reference.step.amplitude_m = amplitude_m;
  r.world.disturbance = false;  // Sec. 6.2: prototype fixed to a table, not worn
  r.world.start_at_rest = true;
  r.duration_s = 0.0;
  r.csv_path.clear();
  // The saturated adaptive law asks for more than talus_adaptive's 20 kN sanity limit on the
  // realistic plant; the table shows what happens rather than the fault.
  r.controller.adaptive.force_fault_n = std::max(r.controller.adaptive.force_fault_n, 1e12);
  char buf[64];
  std::snprintf(buf, sizeof buf, "step %.2f m %s", amplitude_m, controller::law_name(law));
  r.label = buf;
  return r;
}

std::vector<StepRow> run_table72(const RunConfig& base, int threads, bool progress) {
  std::vector<StepRow> rows;
  rows.reserve(std::size(kTable72));
  for (const auto& t : kTable72) rows.push_back(StepRow{t, {}, {}, false});
  parallel_for(static_cast<int>(rows.size()) * 2, threads, [&](int j) {
    auto& row = rows[static_cast<std::size_t>(j / 2)];
    const msg::ControlLaw law = j % 2 == 0 ? msg::LAW_ADAPTIVE_BACKSTEPPING : msg::LAW_PID;
    RunResult r = run(table72_config(row.thesis.amplitude_m, law, base));
    if (progress) {
      std::fprintf(stderr, "step %.2f m %-8s overshoot %.1f %%  settling %.0f ms%s\n", row.thesis.amplitude_m,
                   controller::law_name(law), r.overshoot_pct, r.settling_time_s * 1e3, r.ok ? "" : "  FAILED");
    }
    if (law == msg::LAW_ADAPTIVE_BACKSTEPPING) {
      row.adaptive = std::move(r);
      row.adaptive_computed = true;
    } else {
      row.pid = std::move(r);
    }
  });
  return rows;
}

}  // namespace talus::simrun

namespace talus::simrun {

RunConfig table73_config(const Table73Options& o, double weight_kg, double stride_hz, msg::ControlLaw law) {
  RunConfig c = o.base;
  c.controller.law = law;
  // On the reference itself: controller.yaml's plan_file is one subject's (run_table73 gives each
  // row its own plan for its planned runs).
  c.controller.reference.plan = {};
  c.controller.reference.plan_heel_force_mps2.clear();
  c.world.plant = PlantKind::kRealistic;
  c.world.layers.wearer = 1;
  c.world.weight_kg = weight_kg;
  c.world.start_at_rest = true;
  const double T = 1.0 / stride_hz;
  const int n = o.warmup_strides + o.strides;
  c.world.strides = o.stride_cv > 0.0 ? gait::varying_strides(T, o.stride_cv, n + 2, c.world.seed)
                                      : gait::StrideSchedule::constant(T);
  c.cycles = n;
  c.duration_s = 0.0;
  c.warmup_strides = o.warmup_strides;
  c.progress = false;
  return c;
}

world::SeaWorldParams table73_floor_world(const Table73Options& o, double weight_kg, double stride_hz) {
  Table73Options constant = o;
  constant.stride_cv = 0.0;
  return world_params(table73_config(constant, weight_kg, stride_hz, msg::LAW_PID));
}

namespace {
LawRms law_rms(const RunResult& r, int warmup) {
  LawRms l;
  l.ok = r.ok;
  l.failure = r.failure;
  l.rms_m = r.rms_m;
  double mx = 0.0;
  for (std::size_t i = static_cast<std::size_t>(warmup); i < r.strides.size(); ++i)
    mx = std::max(mx, r.strides[i].max_abs_m);
  l.max_abs_m = mx;
  l.saturated_fraction = r.saturated_fraction;
  l.rms_tracked_m = r.rms_tracked_m;
  l.rms_bound_m = r.rms_bound_m;
  l.rms_vs_gait_m = r.rms_vs_gait_m;
  l.phase_at_detection = r.phase_at_detection;
  l.saturated_fraction_after_warmup = r.saturated_fraction_after_warmup;
  l.saturated_by_tenth = r.saturated_by_tenth;
  return l;
}
}  // namespace

controller::StridePlanFile table73_stride_plan(const Table73Options& o, double weight_kg, double stride_hz) {
  return table73_stride_plan(o, weight_kg, stride_hz, o.plan_fill, o.plan_harmonics);
}

controller::StridePlanFile table73_stride_plan(const Table73Options& o, double weight_kg, double stride_hz, double fill,
                                               int harmonics) {
  FloorOptions f = o.floor_options;
  f.limit_fill = fill;
  return make_stride_plan(table73_floor_world(o, weight_kg, stride_hz), o.base.controller.model.design(), f, harmonics);
}

Table73Result run_table73(const Table73Options& o) {
  struct Job {
    double weight_kg, hz;
    msg::ControlLaw law;
    LawRms* out;
    FloorResult* floor;  // a floor job (and the plan follower's run) instead of a law run
    PlanFollowerResult* follower;
    const controller::StridePlanFile* plan;  // the law runs with this stride plan (nullptr: none)
    int phase_harmonics;                     // the adaptive phase model's terms (0: controller.yaml's)
    bool pid_heel_force = false;             // the PID feeds the plan's heel force forward
  };
  Table73Result t;
  for (int s : o.subjects) {
    if (s < 1 || s > 3) throw std::invalid_argument("Table 7.3 has subjects 1-3");
    t.subjects.push_back({kTable73[static_cast<std::size_t>(s - 1)], {}, {}, {}, {}, {}});
  }
  for (double hz : o.sweep_hz) t.sweep.push_back({hz, {}, {}, {}, {}, {}});
  const double w_sweep = kTable73[static_cast<std::size_t>(std::clamp(o.sweep_subject, 1, 3) - 1)].weight_kg;
  // Each row's stride plan first: its planned law runs need it.
  struct PlanJob {
    double weight_kg, hz;
    PlannedLaws* row;
    double fill;
    int harmonics, phase_harmonics;  // the plan's offset terms; the phase model's in its runs (0: as configured)
    controller::StridePlanFile plan;
  };
  std::vector<PlanJob> plans;
  const int configured_j = o.base.controller.adaptive.phase_model.harmonics;
  auto add_plans = [&](double fill, int harmonics, int phase_harmonics, PlannedLaws Table73Row::*in_subject,
                       PlannedLaws SweepRow::*in_sweep) {
    if (fill <= 0.0) return;
    for (auto& r : t.subjects)
      plans.push_back({r.subject.weight_kg, o.stride_hz, &(r.*in_subject), fill, harmonics, phase_harmonics, {}});
    for (auto& r : t.sweep)
      plans.push_back({w_sweep, r.stride_hz, &(r.*in_sweep), fill, harmonics, phase_harmonics, {}});
  };
  add_plans(o.plan_fill, o.plan_harmonics, 0, &Table73Row::planned, &SweepRow::planned);
  add_plans(o.headroom_fill, o.headroom_harmonics, o.headroom_harmonics, &Table73Row::headroom, &SweepRow::headroom);
  parallel_for(static_cast<int>(plans.size()), o.threads, [&](int i) {
    PlanJob& p = plans[static_cast<std::size_t>(i)];
    p.row->computed = true;
    p.row->limit_fill = p.fill;
    p.row->phase_harmonics = p.phase_harmonics > 0 ? p.phase_harmonics : configured_j;
    try {
      p.plan = table73_stride_plan(o, p.weight_kg, p.hz, p.fill, p.harmonics);
      p.row->rms_vs_reference_m = p.plan.rms_vs_reference_m;
    } catch (const std::exception& e) {  // a world without a floor (layers off): the row says why
      p.row->error = e.what();
    }
    if (o.progress)
      std::fprintf(stderr, "table 7.3: stride plan %d/%zu (%.0f kg, %.2f Hz)\n", i + 1, plans.size(), p.weight_kg,
                   p.hz);
  });
  std::vector<Job> jobs;
  auto add = [&](double kg, double hz, auto& row) {
    jobs.push_back({kg, hz, msg::LAW_ADAPTIVE_BACKSTEPPING, &row.adaptive, nullptr, nullptr, nullptr, 0});
    jobs.push_back({kg, hz, msg::LAW_PID, &row.pid, nullptr, nullptr, nullptr, 0});
    if (o.floor) jobs.push_back({kg, hz, msg::LAW_PID, nullptr, &row.floor, &row.follower, nullptr, 0});
    for (const PlanJob& p : plans) {
      if ((p.row != &row.planned && p.row != &row.headroom) || !p.row->error.empty()) continue;
      jobs.push_back(
          {kg, hz, msg::LAW_ADAPTIVE_BACKSTEPPING, &p.row->adaptive, nullptr, nullptr, &p.plan, p.phase_harmonics});
      jobs.push_back({kg, hz, msg::LAW_PID, &p.row->pid, nullptr, nullptr, &p.plan, p.phase_harmonics});
      jobs.push_back(
          {kg, hz, msg::LAW_PID, &p.row->pid_heel_force, nullptr, nullptr, &p.plan, p.phase_harmonics, true});
    }
  };
  for (auto& r : t.subjects) add(r.subject.weight_kg, o.stride_hz, r);
  for (auto& r : t.sweep) add(w_sweep, r.stride_hz, r);
  std::atomic<int> done{0};
  parallel_for(static_cast<int>(jobs.size()), o.threads, [&](int i) {
    const Job& j = jobs[static_cast<std::size_t>(i)];
    if (j.floor) {
      try {
        *j.floor = tracking_floor(table73_floor_world(o, j.weight_kg, j.hz), o.floor_options);
        // The plan (made at the mean period) followed in the row's own world, strides varying or not.
        PlanFollowerOptions f;
        f.warmup_strides = o.warmup_strides;
        f.strides = o.strides;
        *j.follower = follow_plan(*j.floor, world_params(table73_config(o, j.weight_kg, j.hz, j.law)), f);
      } catch (const std::exception& e) {  // a world without a floor (layers off): the row says why
        *j.floor = FloorResult{};
        j.floor->error = e.what();
      }
    } else {
      RunConfig c = table73_config(o, j.weight_kg, j.hz, j.law);
      c.controller.reference.plan = j.plan ? j.plan->heel : laws::StridePlan{};
      c.controller.reference.plan_heel_force_mps2 = j.plan ? j.plan->heel_force_mps2 : std::vector<double>{};
      if (j.phase_harmonics > 0) c.controller.adaptive.phase_model.harmonics = j.phase_harmonics;
      c.controller.reference.plan_pid_heel_force = j.pid_heel_force;
      *j.out = law_rms(run(c), o.warmup_strides);
    }
    const int d = ++done;
    if (o.progress) {
      std::fprintf(stderr, "table 7.3: %d/%zu runs (%.0f kg, %.2f Hz, %s%s)\n", d, jobs.size(), j.weight_kg, j.hz,
                   j.floor                 ? "tracking floor"
                   : j.pid_heel_force      ? "pid + heel force"
                   : j.law == msg::LAW_PID ? "pid"
                                           : "adaptive",
                   j.plan ? (j.phase_harmonics > 0 ? ", headroom plan" : ", stride plan") : "");
    }
  });
  return t;
}

}  // namespace talus::simrun
