// talus-sim: plant + controller in one process, no DDS, deterministic.
//   talus-sim --table 6.1 [--json]     Table 6.1 cases -> Table 7.1 norms beside the thesis
//   talus-sim --table 7.2 [--json]     step responses (Table 7.2)
//   talus-sim [--config run.yaml] [flags] [--out trace.csv] [--json]   one run
//   talus-sim --rig [--config-dir config/] [--ticks N | --duration S] [--mcap trial.mcap]
//                                       the rig's bridge backend + controller law, offline
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "rig.hpp"
#include "talus/laws/params_fields.hpp"
#include "talus/simrun/run_config.hpp"
#include "talus/simrun/tables.hpp"

namespace fs = std::filesystem;

using namespace talus::simrun;
using nlohmann::json;

namespace {

json norms_json(const LawNorms& n) {
  if (!n.computed) return nullptr;
  json j{{"norm2", n.norm2}, {"norminf_m", n.norminf_m},     {"norm2_last_cycle", n.norm2_last_cycle},
         {"rms_m", n.rms_m}, {"max_force_n", n.max_force_n}, {"ok", n.ok}};
  if (!n.ok) j["failure"] = n.failure;
  return j;
}

double ratio(double a, double b) { return b > 0.0 ? a / b : NAN; }

int print_table71(const TableOptions& o, bool as_json) {
  const auto rows = run_table71(o);
  if (as_json) {
    json cases = json::array();
    for (const auto& r : rows) {
      json c{{"case", r.c.number},
             {"weight_kg", r.c.weight_kg},
             {"stride_s", r.c.stride_s},
             {"q", r.c.q},
             {"adaptive", norms_json(r.adaptive)},
             {"pid", norms_json(r.pid)},
             {"thesis",
              {{"adaptive", {{"norm2", r.thesis.adaptive_norm2}, {"norminf_m", r.thesis.adaptive_norminf_m}}},
               {"pid", {{"norm2", r.thesis.pid_norm2}, {"norminf_m", r.thesis.pid_norminf_m}}}}}};
      if (r.adaptive.computed && r.pid.computed) {
        c["ratio_pid_over_adaptive"] = {{"norm2", ratio(r.pid.norm2, r.adaptive.norm2)},
                                        {"norminf", ratio(r.pid.norminf_m, r.adaptive.norminf_m)}};
      }
      cases.push_back(c);
    }
    json out{{"cases", cases},
             {"settings",
              {{"plant", to_string(o.plant)},
               {"dt_s", o.dt_s},
               {"cycles", o.cycles},
               {"thesis_printed_derivatives", o.thesis_printed_derivatives},
               {"pid_form", talus::laws::to_string(o.pid_form)},
               {"norm2_definition", "||e||_2 over all samples of the run divided by the number of cycles"}}}};
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf("Table 7.1 reproduction: plant %s, dt = %g s, %d cycles, reference derivatives %s\n", to_string(o.plant),
              o.dt_s, o.cycles, o.thesis_printed_derivatives ? "as printed (App. C)" : "exact");
  std::printf("norm2 = ||e||_2 over all samples / cycles [m]; max = ||e||_inf over the run [mm]\n\n");
  std::printf("%4s %4s %5s %2s | %-21s | %-21s | %-13s | %-29s\n", "case", "W", "T", "q", "   adaptive", "   PID",
              "PID/adaptive", "   thesis adaptive | PID");
  std::printf("%4s %4s %5s %2s | %9s %11s | %9s %11s | %6s %6s | %6s %6s | %6s %6s\n", "", "kg", "s", "", "norm2",
              "max mm", "norm2", "max mm", "norm2", "max", "norm2", "max", "norm2", "max");
  for (const auto& r : rows) {
    auto cell = [](const LawNorms& n, char* buf, std::size_t sz) {
      if (!n.computed) std::snprintf(buf, sz, "%9s %11s", "n/a", "n/a");
      else if (!n.ok) std::snprintf(buf, sz, "%9s %11s", "FAILED", "");
      else std::snprintf(buf, sz, "%9.3f %11.2f", n.norm2, n.norminf_m * 1e3);
    };
    char a[64], p[64];
    cell(r.adaptive, a, sizeof a);
    cell(r.pid, p, sizeof p);
    std::printf("%4d %4.0f %5.2f %2d | %s | %s | %6.2f %6.2f | %6.2f %6.0f | %6.2f %6.0f\n", r.c.number, r.c.weight_kg,
                r.c.stride_s, r.c.q, a, p, ratio(r.pid.norm2, r.adaptive.norm2),
                ratio(r.pid.norminf_m, r.adaptive.norminf_m), r.thesis.adaptive_norm2,
                r.thesis.adaptive_norminf_m * 1e3, r.thesis.pid_norm2, r.thesis.pid_norminf_m * 1e3);
  }
  for (const auto& r : rows) {
    if (r.adaptive.computed && !r.adaptive.ok)
      std::printf("case %d adaptive: %s\n", r.c.number, r.adaptive.failure.c_str());
    if (r.pid.computed && !r.pid.ok) std::printf("case %d pid: %s\n", r.c.number, r.pid.failure.c_str());
  }
  return 0;
}

json run_json(const RunResult& r) {
  json j{{"ok", r.ok},
         {"duration_s", r.duration_s},
         {"ticks", r.ticks},
         {"cycles", r.cycles},
         {"norm2", r.norm2},
         {"norm2_last_cycle", r.norm2_last_cycle},
         {"norminf_m", r.norminf_m},
         {"rms_m", r.rms_m},
         {"max_force_n", r.max_force_n},
         {"rms_force_n", r.rms_force_n},
         {"max_current_a", r.max_current_a},
         {"saturated_fraction", r.saturated_fraction},
         {"heel_min_m", r.heel_min_m},
         {"heel_max_m", r.heel_max_m},
         {"transmission_min_m", r.transmission_min_m},
         {"transmission_max_m", r.transmission_max_m},
         {"max_deflection_m", r.max_deflection_m},
         {"max_heel_speed_mps", r.max_heel_speed_mps},
         {"max_motor_current_a", r.max_motor_current_a},
         {"heel_strikes_detected", r.heel_strikes_detected},
         {"final_period_estimate_s", r.final_period_estimate_s},
         {"wall_time_s", r.wall_time_s}};
  if (!r.ok) j["failure"] = r.failure;
  json s = json::array();
  for (const auto& st : r.strides)
    s.push_back({{"start_s", st.start_s}, {"period_s", st.period_s}, {"rms_m", st.rms_m}, {"max_abs_m", st.max_abs_m}});
  j["strides"] = s;
  return j;
}

int print_table72(const RunConfig& base, int threads, bool progress, bool as_json) {
  const auto rows = run_table72(base, threads, progress);
  if (as_json) {
    json steps = json::array();
    for (const auto& r : rows) {
      auto law = [](const RunResult& x, bool computed) -> json {
        if (!computed) return nullptr;
        return json{{"overshoot_pct", x.overshoot_pct},
                    {"settling_time_s", x.settling_time_s},
                    {"settled", x.settled},
                    {"ok", x.ok},
                    {"max_current_a", x.max_current_a},
                    {"saturated_fraction", x.saturated_fraction}};
      };
      steps.push_back(
          {{"amplitude_m", r.thesis.amplitude_m},
           {"adaptive", law(r.adaptive, r.adaptive_computed)},
           {"pid", law(r.pid, true)},
           {"thesis",
            {{"adaptive",
              {{"overshoot_pct", r.thesis.adaptive_overshoot_pct}, {"settling_time_s", r.thesis.adaptive_settling_s}}},
             {"pid", {{"overshoot_pct", r.thesis.pid_overshoot_pct}, {"settling_time_s", r.thesis.pid_settling_s}}}}}});
    }
    std::cout << json{{"steps", steps},
                      {"plant", to_string(base.world.plant)},
                      {"dt_s", base.controller.control_period_s}}
                     .dump(2)
              << "\n";
    return 0;
  }
  std::printf("Table 7.2 reproduction: plant %s, dt = %g s, step at %.2f s, no disturbance (fixed to a table)\n\n",
              to_string(base.world.plant), base.controller.control_period_s,
              base.controller.reference.step.step_time_s);
  std::printf("%7s | %-25s | %-25s | %-27s\n", "step", "  adaptive", "  PID", "  thesis adaptive | PID");
  std::printf("%7s | %11s %13s | %11s %13s | %6s %6s | %6s %6s\n", "m", "overshoot %", "settling ms", "overshoot %",
              "settling ms", "os %", "ms", "os %", "ms");
  for (const auto& r : rows) {
    auto cell = [](const RunResult& x, char* buf, std::size_t n) {
      if (!x.ok) std::snprintf(buf, n, "%25s", "FAILED");
      else if (!x.settled) std::snprintf(buf, n, "%11.1f %13s", x.overshoot_pct, "not settled");
      else std::snprintf(buf, n, "%11.1f %13.0f", x.overshoot_pct, x.settling_time_s * 1e3);
    };
    char a[64], p[64];
    if (!r.adaptive_computed) std::snprintf(a, sizeof a, "%11s %13s", "n/a", "n/a");
    else cell(r.adaptive, a, sizeof a);
    cell(r.pid, p, sizeof p);
    std::printf("%7.2f | %s | %s | %6.1f %6.0f | %6.1f %6.0f\n", r.thesis.amplitude_m, a, p,
                r.thesis.adaptive_overshoot_pct, r.thesis.adaptive_settling_s * 1e3, r.thesis.pid_overshoot_pct,
                r.thesis.pid_settling_s * 1e3);
  }
  return 0;
}

json law_rms_json(const LawRms& l) {
  json j{{"ok", l.ok},
         {"rms_m", l.rms_m},
         {"max_abs_m", l.max_abs_m},
         {"saturated_fraction", l.saturated_fraction},
         {"saturated_fraction_after_warmup", l.saturated_fraction_after_warmup},
         {"saturated_by_tenth", l.saturated_by_tenth},
         {"rms_shaped_m", l.rms_tracked_m},
         {"rms_bound_m", l.rms_bound_m},
         {"rms_vs_gait_m", l.rms_vs_gait_m},
         {"phase_at_detection", l.phase_at_detection}};
  if (!l.ok) j["failure"] = l.failure;
  return j;
}

json floor_json(const FloorResult& f) {
  if (!f.error.empty()) return json{{"error", f.error}};
  if (f.period_s <= 0.0) return nullptr;  // not computed (--no-floor)
  return json{{"converged", f.converged},
              {"rms_m", f.rms_m},
              {"max_abs_m", f.max_abs_m},
              {"shift_s", f.shift_s},
              {"rms_vs_gait_m", f.rms_vs_gait_m},
              {"rms_unsaturated_m", f.rms_unsaturated_m},
              {"limit_fraction", f.limit_fraction},
              {"limit_by_tenth", f.limit_by_tenth},
              {"current_limit_fraction", f.force_limit_fraction},
              {"voltage_limit_fraction", f.voltage_limit_fraction},
              {"limit_fill", f.limit_fill},
              {"force_limit_n", f.force_limit_n},
              {"stall_force_n", f.stall_force_n}};
}

json follower_json(const FloorResult& f, const PlanFollowerResult& r) {
  if (f.period_s <= 0.0) return nullptr;
  return json{{"rms_m", r.rms_m}, {"max_abs_m", r.max_abs_m}, {"saturated_fraction", r.saturated_fraction}};
}

json planned_json(const PlannedLaws& p) {
  if (!p.computed) return nullptr;  // --no-plan
  if (!p.error.empty()) return json{{"error", p.error}};
  return json{{"limit_fill", p.limit_fill},
              {"rms_vs_reference_m", p.rms_vs_reference_m},
              {"phase_model_harmonics", p.phase_harmonics},
              {"adaptive", law_rms_json(p.adaptive)},
              {"pid", law_rms_json(p.pid)},
              {"pid_heel_force", law_rms_json(p.pid_heel_force)}};
}

json shaping_json(const talus::controller::ControllerConfig& c) {
  const auto p = talus::controller::shaping_params(c);
  if (!p.enabled) return json{{"enabled", false}};
  const auto l = talus::laws::reference_shaper_limits(p.actuator);
  return json{{"enabled", true},
              {"max_speed_mps", p.max_speed_mps()},
              {"max_accel_mps2", p.max_accel_mps2()},
              {"actuator_speed_mps", l.speed_mps},
              {"actuator_force_n", l.force_n},
              {"moving_mass_kg", p.actuator.moving_mass_kg},
              {"bandwidth_radps", p.bandwidth_radps},
              {"smoothing_radps", p.smoothing_radps},
              {"preview_s", p.preview()}};
}

// One stride of a row's tracking floor as CSV (scripts/plot-stride.sh), written whole or not at all.
void write_floor_csv(const FloorResult& f, const std::string& path) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp);
    out << "phase,reference_m,heel_m,force_n,nut_m,nut_speed_mps,force_limit_n,emf_force_n,stall_force_n\n";
    char line[256];
    const std::size_t n = f.force_n.size();
    for (std::size_t k = 0; k < n; ++k) {
      const double v = 0.5 * (f.nut_speed_mps[k] + f.nut_speed_mps[(k + 1) % n]);
      std::snprintf(line, sizeof line, "%.6f,%.9g,%.9g,%.6g,%.9g,%.6g,%.6g,%.6g,%.6g\n", f.t_s[k] / f.period_s,
                    f.reference_m[k], f.heel_m[k], f.force_n[k], f.nut_m[k], f.nut_speed_mps[k],
                    f.limit_fill * f.force_limit_n, f.force_n[k] + f.emf_n_s_per_m * v, f.limit_fill * f.stall_force_n);
      out << line;
    }
    if (!out.flush()) throw std::runtime_error("--floor-csv: cannot write " + tmp);
  }
  fs::rename(tmp, path);
}

int print_table73(const Table73Options& o, bool as_json, const std::string& floor_csv) {
  const Table73Result t = run_table73(o);
  if (!floor_csv.empty()) {
    const auto it = std::find_if(t.subjects.begin(), t.subjects.end(),
                                 [&](const Table73Row& r) { return r.subject.number == o.sweep_subject; });
    if (it == t.subjects.end() || it->floor.period_s <= 0.0)
      throw std::invalid_argument("--floor-csv: no floor of subject " + std::to_string(o.sweep_subject) +
                                  (it != t.subjects.end() && !it->floor.error.empty() ? ": " + it->floor.error : ""));
    write_floor_csv(it->floor, floor_csv);
  }
  if (as_json) {
    json subjects = json::array(), sweep = json::array();
    for (const auto& r : t.subjects) {
      subjects.push_back(
          {{"subject", r.subject.number},
           {"weight_kg", r.subject.weight_kg},
           {"adaptive", law_rms_json(r.adaptive)},
           {"pid", law_rms_json(r.pid)},
           {"floor", floor_json(r.floor)},
           {"plan_follower", follower_json(r.floor, r.follower)},
           {"stride_plan", planned_json(r.planned)},
           {"stride_plan_headroom", planned_json(r.headroom)},
           {"thesis",
            {{"adaptive_rms_m", r.subject.thesis_adaptive_rms_m}, {"pid_rms_m", r.subject.thesis_pid_rms_m}}}});
    }
    for (const auto& r : t.sweep) {
      sweep.push_back({{"stride_hz", r.stride_hz},
                       {"subject", o.sweep_subject},
                       {"adaptive", law_rms_json(r.adaptive)},
                       {"pid", law_rms_json(r.pid)},
                       {"floor", floor_json(r.floor)},
                       {"plan_follower", follower_json(r.floor, r.follower)},
                       {"stride_plan", planned_json(r.planned)},
                       {"stride_plan_headroom", planned_json(r.headroom)}});
    }
    json out{{"subjects", subjects},
             {"sweep", sweep},
             {"settings",
              {{"plant", "realistic"},
               {"wearer", true},
               {"stride_hz", o.stride_hz},
               {"stride_cv", o.stride_cv},
               {"strides", o.strides},
               {"warmup_strides", o.warmup_strides},
               {"control_period_s", o.base.controller.control_period_s},
               {"gamma", o.base.controller.adaptive.gains.gamma},
               {"grf_scale", o.base.world.grf_scale},
               {"saturated_fraction", "of all ticks of the run, warm-up included"},
               {"saturated_by_tenth",
                "of the ticks after warm-up, those saturated with the wearer's true gait phase in each tenth of the "
                "stride (the first: heel strike to 10 %); the ten sum to saturated_fraction_after_warmup"},
               {"rms_m", "z_h - the original (target) reference"},
               {"rms_shaped_m", "z_h - the shaped reference the law tracked"},
               {"rms_bound_m", "shaped - original reference: no law on this actuator does better"},
               {"rms_vs_gait_m", "z_h - the healthy trajectory at the true gait phase (the wearer's own gait)"},
               {"phase_at_detection", "the stride phase the reference gave each strike at the end of the run"},
               {"floor",
                "the best periodic tracking any controller could reach on this actuator knowing the stride in "
                "advance, over reference timings (shift_s); limit_fraction: share of the stride at the current or "
                "back-EMF limit; rms_unsaturated_m: the same held 5 % inside both limits (never saturated)"},
               {"plan_follower",
                "the floor's force as feed-forward + a PD on the nut towards the floor's plan, timed by the true gait "
                "phase, in the row's world: an oracle that knows the wearer model, not a shipped law"},
               {"stride_plan",
                "both laws again with the row's own stride plan (controller.yaml reference.plan_file; talus-sim "
                "--write-plan): the floor at the reference's own timing on limit_fill of the limits, its heel as the "
                "reference's offset and its heel force as the adaptive phase model's prior; rms_vs_reference_m: the "
                "plan's own heel against the reference; pid_heel_force: the PID also feeding the plan's heel force "
                "forward (reference.plan_pid_heel_force; not the thesis's PID, which has no model of the load)"},
               {"stride_plan_headroom",
                "the same with a plan on limit_fill of the limits that leaves the laws headroom, its offset and the "
                "adaptive phase model on phase_model_harmonics Fourier terms"},
               {"calibrate_phase", o.base.controller.reference.gait.calibration.enabled},
               {"shaping", shaping_json(o.base.controller)}}}};
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf(
      "Table 7.3: realistic plant + wearer, %.2f Hz stride (cv %.2f), %d strides after %d warm-up, "
      "RMS of z_h - z_ref [mm]; gamma = %g\n",
      o.stride_hz, o.stride_cv, o.strides, o.warmup_strides, o.base.controller.adaptive.gains.gamma);
  const auto sp = talus::controller::shaping_params(o.base.controller);
  if (sp.enabled) {
    std::printf(
        "reference shaping: |dz| <= %.3f m/s, |d2z| <= %.2f m/s^2 (actuator %.3f m/s, %.0f N on %.1f kg), "
        "preview %.0f ms\n",
        sp.max_speed_mps(), sp.max_accel_mps2(), talus::laws::reference_shaper_limits(sp.actuator).speed_mps,
        talus::laws::reference_shaper_limits(sp.actuator).force_n, sp.actuator.moving_mass_kg, sp.preview() * 1e3);
  } else {
    std::printf("reference shaping: off\n");
  }
  std::printf(
      "RMS: against the original reference; shaped: against the shaped reference the law tracked; bound: "
      "shaped - original (what the nut cannot follow within the limits; the heel, on a spring and pulled by the "
      "wearer, can beat it); sat: of the strides after warm-up\n\n");
  std::printf("%7s %5s | %-32s | %-32s | %6s | %7s | %-13s\n", "subject", "kg", " adaptive: RMS shaped  max  sat",
              " PID: RMS shaped  max  sat", "bound", "PID/ad.", "thesis ad.|PID");
  auto cell = [](const LawRms& l) {
    static thread_local char b[64];
    if (!l.ok) std::snprintf(b, sizeof b, "%32s", "FAILED");
    else
      std::snprintf(b, sizeof b, "%7.2f %6.2f %6.2f %6.1f%%", l.rms_m * 1e3, l.rms_tracked_m * 1e3, l.max_abs_m * 1e3,
                    100 * l.saturated_fraction_after_warmup);
    return std::string(b);
  };
  for (const auto& r : t.subjects) {
    std::printf("%7d %5.0f | %s | %s | %6.2f | %7.2f | %5.2f | %5.2f\n", r.subject.number, r.subject.weight_kg,
                cell(r.adaptive).c_str(), cell(r.pid).c_str(), r.pid.rms_bound_m * 1e3,
                ratio(r.pid.rms_m, r.adaptive.rms_m), r.subject.thesis_adaptive_rms_m * 1e3,
                r.subject.thesis_pid_rms_m * 1e3);
  }
  std::printf("\nFig. 7.6: subject %d at varying stride frequency\n", o.sweep_subject);
  for (const auto& r : t.sweep) {
    std::printf("%5.2f Hz      | %s | %s | %6.2f | %7.2f\n", r.stride_hz, cell(r.adaptive).c_str(), cell(r.pid).c_str(),
                r.pid.rms_bound_m * 1e3, ratio(r.pid.rms_m, r.adaptive.rms_m));
  }
  auto planned_rows = [&](PlannedLaws Table73Row::*in_subject, PlannedLaws SweepRow::*in_sweep) {
    auto planned_row = [&](const char* label, const PlannedLaws& p) {
      if (!p.error.empty()) {
        std::printf("%-13s | no stride plan: %s\n", label, p.error.c_str());
        return;
      }
      std::printf("%-13s | %s | %s | %6.2f | %7.2f | %s | %7.2f\n", label, cell(p.adaptive).c_str(),
                  cell(p.pid).c_str(), p.rms_vs_reference_m * 1e3, ratio(p.pid.rms_m, p.adaptive.rms_m),
                  cell(p.pid_heel_force).c_str(), ratio(p.pid_heel_force.rms_m, p.adaptive.rms_m));
    };
    std::printf("%-13s | %-32s | %-32s | %6s | %7s | %-32s | %7s\n", "", " adaptive: RMS planned max  sat",
                " PID: RMS planned  max  sat", "plan", "PID/ad.", " PID + heel force: RMS ... sat", "ratio");
    char label[32];
    for (const auto& r : t.subjects) {
      std::snprintf(label, sizeof label, "%7d %5.0f", r.subject.number, r.subject.weight_kg);
      planned_row(label, r.*in_subject);
    }
    for (const auto& r : t.sweep) {
      std::snprintf(label, sizeof label, "%5.2f Hz", r.stride_hz);
      planned_row(label, r.*in_sweep);
    }
  };
  if (o.plan_fill > 0.0) {
    std::printf(
        "\nwith the subject's stride plan (controller.yaml reference.plan_file, made for the row's weight and stride "
        "on %.0f %% of the limits; its heel force is the adaptive phase model's prior): RMS against the same "
        "reference; plan: the plan's own heel against it\n",
        100 * o.plan_fill);
    planned_rows(&Table73Row::planned, &SweepRow::planned);
  }
  if (o.headroom_fill > 0.0) {
    std::printf(
        "\nwith a headroom plan (on %.0f %% of the limits, its offset and the adaptive phase model on %d Fourier "
        "terms; config/plans/subject-2-headroom.yaml is subject 2's)\n",
        100 * o.headroom_fill, o.headroom_harmonics);
    planned_rows(&Table73Row::headroom, &SweepRow::headroom);
  }
  std::printf("\nagainst the wearer's own gait (true phase) [mm], and the phase at detection the reference %s:\n",
              o.base.controller.reference.gait.calibration.enabled ? "learned" : "was given");
  for (const auto& r : t.subjects) {
    std::printf("%7d %5.0f | adaptive %6.2f  phase %.3f | PID %6.2f  phase %.3f\n", r.subject.number,
                r.subject.weight_kg, r.adaptive.rms_vs_gait_m * 1e3, r.adaptive.phase_at_detection,
                r.pid.rms_vs_gait_m * 1e3, r.pid.phase_at_detection);
  }
  std::printf(
      "\nwhere the laws saturate [%% of the ticks after warm-up, by tenth of the wearer's stride; 0: heel strike to "
      "10 %%]:\n%-27s |",
      "");
  for (int k = 0; k < 10; ++k) std::printf(" %4d", k);
  std::printf(" |  all\n");
  auto tenths = [](const char* label, const char* what, const std::array<double, 10>& by_tenth, double all,
                   const char* note) {
    std::printf("%-13s %-13s |", label, what);
    for (const double f : by_tenth) std::printf(" %4.1f", 100 * f);
    std::printf(" | %4.1f%s\n", 100 * all, note);
  };
  auto tenths_row = [&](const char* label, const char* law, const LawRms& l) {
    if (l.ok) tenths(label, law, l.saturated_by_tenth, l.saturated_fraction_after_warmup, "");
  };
  for (const auto& r : t.subjects) {
    char label[32];
    std::snprintf(label, sizeof label, "%7d %5.0f", r.subject.number, r.subject.weight_kg);
    if (r.floor.error.empty() && r.floor.period_s > 0.0)
      tenths(label, "floor", r.floor.limit_by_tenth, r.floor.limit_fraction, "  (at a limit)");
    tenths_row(label, "adaptive", r.adaptive);
    tenths_row(label, "PID", r.pid);
    if (r.planned.error.empty() && r.planned.computed) {
      tenths_row(label, "adaptive+plan", r.planned.adaptive);
      tenths_row(label, "PID+plan", r.planned.pid);
      tenths_row(label, "PID+plan+F", r.planned.pid_heel_force);
    }
    if (r.headroom.error.empty() && r.headroom.computed) {
      tenths_row(label, "adaptive+hdrm", r.headroom.adaptive);
      tenths_row(label, "PID+hdrm", r.headroom.pid);
      tenths_row(label, "PID+hdrm+F", r.headroom.pid_heel_force);
    }
  }
  if (o.floor) {
    std::printf(
        "\ntracking floor [mm]: the best any controller could do on %.0f %% of this actuator's limits (|F| <= %.0f N, "
        "back-EMF at the bus voltage), knowing the stride in advance and timing the reference at will (shift: + leads "
        "the wearer's "
        "gait); unsaturated: the same held 5 %% inside both limits; plan follower: the floor's force + a PD on the "
        "nut towards its plan, timed by the true phase (an oracle: it knows the wearer model)\n",
        100 * o.floor_options.limit_fill, t.subjects.empty() ? 0.0 : t.subjects[0].floor.force_limit_n);
    std::printf("%-13s | %6s %6s %9s %9s %9s %7s | %11s | %13s %6s | %8s %8s\n", "", "floor", "max", "at limits",
                "(current", "voltage)", "shift", "unsaturated", "plan follower", "sat", "ad./fl.", "PID/fl.");
    auto floor_row = [](const char* label, const auto& row) {
      const FloorResult& f = row.floor;
      if (!f.error.empty()) {
        std::printf("%-13s | no floor: %s\n", label, f.error.c_str());
        return;
      }
      std::printf("%-13s | %6.2f %6.2f %8.1f%% %8.1f%% %8.1f%% %+4.0f ms | %11.2f | %13.2f %5.1f%% | %8.1f %8.1f%s\n",
                  label, f.rms_m * 1e3, f.max_abs_m * 1e3, 100 * f.limit_fraction, 100 * f.force_limit_fraction,
                  100 * f.voltage_limit_fraction, f.shift_s * 1e3, f.rms_unsaturated_m * 1e3, row.follower.rms_m * 1e3,
                  100 * row.follower.saturated_fraction, ratio(row.adaptive.rms_m, f.rms_m),
                  ratio(row.pid.rms_m, f.rms_m), f.converged ? "" : "  (not converged)");
    };
    char label[32];
    for (const auto& r : t.subjects) {
      std::snprintf(label, sizeof label, "%7d %5.0f", r.subject.number, r.subject.weight_kg);
      floor_row(label, r);
    }
    for (const auto& r : t.sweep) {
      std::snprintf(label, sizeof label, "%5.2f Hz", r.stride_hz);
      floor_row(label, r);
    }
  }
  for (const auto& r : t.subjects) {
    if (!r.adaptive.ok) std::printf("subject %d adaptive: %s\n", r.subject.number, r.adaptive.failure.c_str());
    if (!r.pid.ok) std::printf("subject %d pid: %s\n", r.subject.number, r.pid.failure.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"talus-sim: series-elastic orthosis plant + control law in one process (no DDS)"};
  std::string table, config_path, law, plant, reference, pid_form, pid_integral, out;
  std::vector<std::string> layers;
  std::vector<double> strides;
  std::vector<int> cases;
  double weight = 0, stride = 0, duration = 0, dt = 0, stride_cv = -1, step_amplitude = 0;
  int q = 0, cycles = 0, csv_every = 0, threads = 2, stride_count = 50, warmup = -1;
  std::uint64_t seed = 0;
  bool as_json = false, quiet = false, printed_derivs = false, exact_derivs = false, no_floor = false;
  double floor_fill = 1.0, floor_step = 0.002, plan_fill = 1.0;
  bool no_plan = false;
  std::string write_plan;
  int plan_harmonics = 30;
  double headroom_fill = talus::simrun::kHeadroomFill;
  int headroom_harmonics = talus::simrun::kHeadroomHarmonics;
  std::string floor_csv;

  app.add_option("--table", table,
                 "Reproduce a thesis table: 6.1 (= 7.1 norms), 7.2 (step responses) or 7.3 (treadmill subjects + Fig. "
                 "7.6 sweep)")
      ->check(CLI::IsMember({"6.1", "7.1", "7.2", "7.3"}));
  app.add_flag("--no-floor", no_floor, "--table 7.3: skip the tracking floor (the best any controller could do)");
  app.add_option("--floor-fill", floor_fill,
                 "--table 7.3: share of the actuator's limits the tracking floor's plan may use (1 = all)")
      ->check(CLI::Range(0.05, 1.0));
  app.add_option("--floor-csv", floor_csv, "--table 7.3: write subject 2's floor stride as CSV (plot-stride.sh)");
  app.add_flag("--no-plan", no_plan,
               "--table 7.3: skip the laws' runs with each row's stride plans (the plan and the headroom plan)");
  app.add_option("--write-plan", write_plan,
                 "Write the stride plan of a subject (--weight, default 58 kg) at a stride (--stride, default "
                 "1/0.67 s) on --plan-fill of the limits, its offset as --plan-harmonics terms, for controller.yaml "
                 "reference.plan_file");
  app.add_option("--plan-fill", plan_fill,
                 "--table 7.3, --write-plan: share of the actuator's limits the stride plan may use (default 1)")
      ->check(CLI::Range(0.05, 1.0));
  app.add_option("--headroom-fill", headroom_fill,
                 "--table 7.3: share of the limits the headroom plan may use, 0.05-1 (0 = skip those runs)")
      ->check([](const std::string& v) {
        double f = -1.0;
        try {
          f = std::stod(v);
        } catch (const std::exception&) {
        }
        return f == 0.0 || (f >= 0.05 && f <= 1.0) ? std::string() : "must be 0 or in [0.05, 1], got " + v;
      })
      ->capture_default_str();
  app.add_option("--headroom-harmonics", headroom_harmonics,
                 "--table 7.3: Fourier terms of the headroom plan's offset and of the adaptive phase model in its runs")
      ->check(CLI::Range(1, talus::adaptive::kMaxPhaseHarmonics))
      ->capture_default_str();
  app.add_option("--plan-harmonics", plan_harmonics,
                 "--table 7.3, --write-plan: Fourier terms of the stride plan's heel offset (default 30)")
      ->check(CLI::Range(1, 64));
  app.add_option("--floor-step", floor_step, "--table 7.3: the tracking floor's input grid [s] (default 0.002)")
      ->check(CLI::Range(0.0005, 0.05));
  app.add_option("--config", config_path, "YAML file with a single-run configuration (see config/sim/)")
      ->check(CLI::ExistingFile);
  app.add_option("--law", law, "pid | adaptive (--rig: also switched-cable)")
      ->check(CLI::IsMember({"pid", "adaptive", "switched-cable"}));
  app.add_option("--plant", plant, "thesis | realistic | euler")
      ->check(CLI::IsMember({"thesis", "realistic", "euler"}));
  app.add_option("--layer", layers,
                 "Fidelity layer override NAME=0|1 (motor, screw, friction, end_stops, noise, "
                 "quantization, estimate_velocities); repeatable");
  app.add_option("--reference", reference, "sim-truth (= clock: the simulated gait phase) | fsr | step")
      ->check(CLI::IsMember({"clock", "sim-truth", "fsr", "step"}));
  app.add_option("--weight", weight, "Subject mass [kg]");
  app.add_option("--stride", stride, "Constant stride period [s]");
  app.add_option("--strides", strides, "Stride period sequence [s] (repeats)")->delimiter(',');
  app.add_option("--stride-cv", stride_cv,
                 "Random stride-to-stride variation (coefficient of variation) around --stride");
  app.add_option("--stride-count", stride_count, "Length of the random stride sequence");
  app.add_option("--q", q, "Number of disturbance frequencies assumed by the adaptive law");
  app.add_option("--cycles", cycles, "Run length in strides (if --duration is not given)");
  app.add_option("--duration", duration, "Run length [s]");
  app.add_option("--dt", dt, "Control period [s] (thesis: 1e-5)");
  app.add_option("--seed", seed, "Seed for sensor noise and random strides");
  app.add_option("--warmup-strides", warmup, "Strides excluded from the RMS at the start");
  app.add_option("--pid-form", pid_form, "appendix_c | consistent")->check(CLI::IsMember({"appendix_c", "consistent"}));
  app.add_option("--pid-integral", pid_integral, "appendix_c | integrator")
      ->check(CLI::IsMember({"appendix_c", "integrator"}));
  app.add_flag("--printed-derivatives", printed_derivs, "Use Appendix C's reference derivative formulas (d/dphi)");
  app.add_flag("--exact-derivatives", exact_derivs, "Use exact time derivatives (default for single runs)");
  app.add_option("--step-amplitude", step_amplitude, "Step height for --reference step [m]");
  app.add_option("--cases", cases, "Table 6.1 cases to run (default all)")->delimiter(',');
  app.add_option("--out", out, "CSV trace, one row per control tick");
  app.add_option("--csv-every", csv_every, "Write every N-th tick to the CSV");
  app.add_option("--threads", threads, "Worker threads for tables (max 2)")->check(CLI::Range(1, 2));
  double blend = -1, fault_n = -1, model_m1 = -1, grf_scale = -1, current_limit = -1;
  bool at_rest = false;
  double wearer_k = -1, wearer_b = -1;
  app.add_option("--wearer-stiffness", wearer_k,
                 "Wearer ankle impedance towards the healthy trajectory [N/m] (0 = off)");
  app.add_option("--wearer-damping", wearer_b, "Wearer damping [N s/m]");
  app.add_option("--model-m1", model_m1, "Transmission (nut) mass m1 [kg] (thesis 0.5)");
  double reflected = -1;
  app.add_option("--law-reflected-mass", reflected, "Reflected motor/screw inertia the laws add to m1 [kg]");
  app.add_option("--grf-scale", grf_scale, "Scale of the ground-reaction disturbance (Appendix C grfconst)");
  app.add_option("--current-limit", current_limit, "Motor current limit [A] (realistic plant)");
  app.add_flag("--start-at-rest", at_rest, "Start hanging at rest on z_ref(0) instead of all states 0");
  app.add_option("--adaptive-blend", blend,
                 "talus_adaptive start-up blend time [s] (single runs: 0.2 as talus-controller; 0 = thesis start)");
  app.add_option("--adaptive-force-fault", fault_n, "talus_adaptive |F| fault limit [N] (0 = library default)");
  std::string controller_config;
  app.add_option("--controller-config", controller_config,
                 "talus-controller's controller.yaml: law, control period, model, actuator, adaptive and pid gains "
                 "(applied after --config, before the other flags)")
      ->check(CLI::ExistingFile);
  RigOptions rig;
  bool rig_mode = false;
  app.add_flag("--rig", rig_mode,
               "Run the rig's own software offline: the bridge backend from bridge.yaml and the controller law from "
               "controller.yaml (--controller-config), ticked together without DDS; --duration is simulated seconds");
  app.add_option("--config-dir", rig.config_dir, "--rig: folder with talus.yaml, bridge.yaml, controller.yaml")
      ->check(CLI::ExistingDirectory);
  app.add_option("--bridge-config", rig.bridge_config, "--rig: bridge.yaml (default: <config-dir>/bridge.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--device", rig.device, "--rig: device name from talus.yaml (default: the files')");
  app.add_option("--backend", rig.backend, "--rig: sim-sea | sim-cable | replay (default: bridge.yaml's)")
      ->check(CLI::IsMember({"sim-sea", "sim-cable", "replay"}));
  app.add_option("--ticks", rig.ticks, "--rig: run length in bridge ticks (default: from --duration, 10 s)");
  app.add_option("--mcap", rig.mcap_path, "--rig: write the trial as MCAP (the format talus-record writes)");
  app.add_option("--safety-config", rig.safety_config,
                 "--rig: safety.yaml whose limits are checked every tick (default: <config-dir>/safety.yaml)")
      ->check(CLI::ExistingFile);
  app.add_option("--arm-at", rig.arm_at_s,
                 "--rig: arm at these simulated times [s], comma-separated (default: armed from the start)")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  app.add_option("--disarm-at", rig.disarm_at_s, "--rig: disarm at these simulated times [s], comma-separated")
      ->delimiter(',')
      ->check(CLI::NonNegativeNumber);
  std::vector<double> adaptive_poles, pid_outer, pid_inner;
  double ke2 = -1, ke3 = -1, gamma = -1, rho2 = -1, rho3 = -1, lyap_q = -1, x_zeta = -1, x_wn = -1;
  double pid_zeta = -1, pid_wn = -1, theta_prior_period_s = -1;
  int delay_ticks = -1;
  app.add_option("--actuator-delay-ticks", delay_ticks, "Extra control periods before a command reaches the plant");
  app.add_option("--theta-prior-period", theta_prior_period_s,
                 "Adaptive law: theta_hat(0) for the harmonics of this stride period [s] (0 = theta_hat(0) = 0)");
  std::vector<double> observer_poles;
  app.add_option("--x-damping", x_zeta,
                 "Adaptive law: eig(A+BK) as s^2 + 2 zeta wn s + wn^2 with this zeta (instead of --adaptive-poles)");
  app.add_option("--x-wn", x_wn, "Adaptive law: wn for --x-damping [rad/s] (0 = sqrt(k/m2))");
  app.add_option("--observer-poles", observer_poles, "Adaptive law: eigenvalues of G [rad/s], 2q+1 values")
      ->delimiter(',');
  app.add_option("--pid-outer-damping", pid_zeta, "PID: outer poles as s^2 + 2 zeta wn s + wn^2 with this zeta");
  app.add_option("--pid-outer-wn", pid_wn, "PID: wn for --pid-outer-damping [rad/s] (0 = sqrt(k/m2))");
  double ki_outer = -1, ki_inner = -1, ki_extra_outer = -1, ki_extra_inner = -1;
  app.add_option("--adaptive-poles", adaptive_poles, "Adaptive law: eig(A+BK) [rad/s], two values")->delimiter(',');
  app.add_option("--ke2", ke2, "Adaptive law K_e2 [1/s]");
  app.add_option("--ke3", ke3, "Adaptive law K_e3 [1/s]");
  app.add_option("--gamma", gamma, "Adaptive law adaptation gain (0 = off)");
  app.add_option("--lyapunov-q", lyap_q, "Adaptive law Lyapunov weight q ((A+BK)^T P + P (A+BK) = -q I)");
  app.add_option("--rho2", rho2, "Adaptive law nonlinear damping rho2");
  app.add_option("--rho3", rho3, "Adaptive law nonlinear damping rho3");
  app.add_option("--pid-outer-poles", pid_outer, "PID outer poles [rad/s], two values")->delimiter(',');
  app.add_option("--pid-inner-poles", pid_inner, "PID inner poles [rad/s], two values")->delimiter(',');
  app.add_option("--pid-ki-outer", ki_outer, "PID K_I");
  app.add_option("--pid-ki-inner", ki_inner, "PID K_I2");
  app.add_option("--pid-ki-extra-outer", ki_extra_outer, "PID genuine integrator on e1 [1/s^3]");
  app.add_option("--pid-ki-extra-inner", ki_extra_inner, "PID genuine integrator on e2 [1/s]");
  app.add_flag("--json", as_json, "Machine-readable output on stdout");
  app.add_flag("--quiet", quiet, "No progress on stderr");
  CLI11_PARSE(app, argc, argv);
  // Table 7.3 runs the product's law configuration unless told otherwise.
  if (table == "7.3" && controller_config.empty()) controller_config = "config/controller.yaml";

  try {
    if (rig_mode) {
      rig.controller_config = controller_config;
      rig.law = law;
      if (app.count("--duration")) rig.duration_s = duration;
      if (!out.empty()) rig.csv_path = out;
      rig.progress = !quiet;
      rig.as_json = as_json;
      return run_rig(rig);
    }
    // The thesis simulation, or the product's law with --controller-config; then the run file,
    // controller.yaml's law sections and the flags, each overriding fields of those structs.
    RunConfig cfg;
    const int q_file = config_path.empty() ? 0 : run_file_q(config_path);
    cfg.controller = thesis_controller(app.count("--q") ? q : (q_file > 0 ? q_file : 1));
    // A single run starts the adaptive law from the measured state, as talus-controller does (the
    // start-up blend of AdaptiveLawParams and config/controller.yaml); the tables keep the thesis
    // start their cases define (TableOptions). A run file, controller.yaml or --adaptive-blend
    // overrides it.
    if (table.empty()) cfg.controller.adaptive.blend_time_s = talus::adaptive::AdaptiveLawParams{}.blend_time_s;
    // Its |F| fault limit depends on the plant, known once the files and flags are read (below).
    const double thesis_force_fault_n = cfg.controller.adaptive.force_fault_n;
    if (table.empty()) cfg.controller.adaptive.force_fault_n = NAN;  // "not set"
    if (!config_path.empty()) apply_run_file(config_path, cfg);
    if (!controller_config.empty()) apply_controller_file(controller_config, cfg);
    auto& cc = cfg.controller;
    auto& ad = cc.adaptive;
    auto& pid = cc.pid;
    auto& w = cfg.world;
    auto pair = [](const std::vector<double>& v, const char* flag) {
      if (v.size() != 2) throw std::runtime_error(std::string(flag) + " needs two values");
      return std::array<double, 2>{v[0], v[1]};
    };
    if (!adaptive_poles.empty()) ad.gains.x_poles_radps = pair(adaptive_poles, "--adaptive-poles");
    if (ke2 >= 0) ad.gains.ke2 = ke2;
    if (ke3 >= 0) ad.gains.ke3 = ke3;
    if (gamma >= 0) ad.gains.gamma = gamma;
    if (lyap_q > 0) ad.gains.lyapunov_q = lyap_q;
    if (x_zeta >= 0) ad.gains.x_damping_ratio = x_zeta;
    if (x_wn >= 0) ad.gains.x_natural_frequency_radps = x_wn;
    if (rho2 >= 0) ad.gains.rho2 = rho2;
    if (rho3 >= 0) ad.gains.rho3 = rho3;
    if (!observer_poles.empty()) ad.observer.poles_radps = observer_poles;
    if (theta_prior_period_s >= 0) ad.theta_prior_period_s = theta_prior_period_s;
    if (app.count("--q")) ad.observer.q = q;
    if (blend >= 0) ad.blend_time_s = blend;
    if (fault_n == 0) ad.force_fault_n = talus::adaptive::AdaptiveLawParams{}.force_fault_n;  // library default
    if (fault_n > 0) ad.force_fault_n = fault_n;
    if (pid_zeta >= 0) pid.outer_damping_ratio = pid_zeta;
    if (pid_wn >= 0) pid.outer_natural_frequency_radps = pid_wn;
    if (!pid_outer.empty()) pid.outer_poles_radps = pair(pid_outer, "--pid-outer-poles");
    if (!pid_inner.empty()) pid.inner_poles_radps = pair(pid_inner, "--pid-inner-poles");
    if (ki_outer >= 0) pid.k_i_outer = ki_outer;
    if (ki_inner >= 0) pid.k_i_inner = ki_inner;
    if (ki_extra_outer >= 0) pid.ki_extra_outer = ki_extra_outer;
    if (ki_extra_inner >= 0) pid.ki_extra_inner = ki_extra_inner;
    if (!pid_form.empty()) talus::laws::parse(pid_form.c_str(), pid.form);
    if (!pid_integral.empty()) talus::laws::parse(pid_integral.c_str(), pid.integral);
    if (!law.empty()) {
      if (law == "switched-cable") throw std::runtime_error("--law switched-cable needs --rig (a cable device)");
      cc.law = talus::controller::parse_law(law);
    }
    if (!reference.empty()) {
      talus::controller::parse(reference == "clock" ? "sim-truth" : reference.c_str(), cc.reference.source);
    }
    if (printed_derivs) cc.reference.printed_derivatives = true;
    if (exact_derivs) cc.reference.printed_derivatives = false;
    if (app.count("--step-amplitude")) cc.reference.step.amplitude_m = step_amplitude;
    if (app.count("--dt")) cc.control_period_s = dt;
    if (model_m1 > 0) cc.model.plant.m1_kg = model_m1;
    if (reflected >= 0) cc.model.reflected_mass_kg = reflected;
    if (current_limit > 0) cc.actuator.current_limit_a = current_limit;
    if (!plant.empty()) parse(plant.c_str(), w.plant);
    for (const auto& l : layers) apply_layer_override(l, w.layers);
    if (app.count("--weight")) w.weight_kg = weight;
    if (app.count("--seed")) w.seed = seed;
    if (app.count("--stride")) w.strides = talus::gait::StrideSchedule::constant(stride);
    if (app.count("--strides")) w.strides = talus::gait::StrideSchedule{strides, true};
    if (stride_cv >= 0.0)
      w.strides = talus::gait::varying_strides(w.strides.period(0), stride_cv, stride_count, w.seed);
    if (grf_scale >= 0) w.grf_scale = grf_scale;
    if (at_rest) w.start_at_rest = true;
    if (wearer_k >= 0) w.wearer_stiffness_npm = wearer_k;
    if (wearer_b >= 0) w.wearer_damping_nspm = wearer_b;
    if (delay_ticks >= 0) cfg.actuator_delay_ticks = delay_ticks;
    if (app.count("--cycles")) cfg.cycles = cycles;
    if (app.count("--duration")) cfg.duration_s = duration;
    if (warmup >= 0) cfg.warmup_strides = warmup;
    if (!out.empty()) cfg.csv_path = out;
    if (app.count("--csv-every")) cfg.csv_every = csv_every;
    cfg.progress = !quiet;
    if (std::isnan(ad.force_fault_n)) {
      // Not set by a file or --adaptive-force-fault. On the realistic plant the thesis gains ask
      // for far more than the 5 A drive gives (MN at dt 1e-5, from the noise on estimated
      // velocities): the limit there only catches a blow-up, as in Table 7.2 and
      // config/sim/realistic-treadmill.yaml. Elsewhere the thesis law's own.
      ad.force_fault_n = w.plant == PlantKind::kRealistic ? 1e12 : thesis_force_fault_n;
    }
    if (cfg.label.empty()) cfg.label = talus::controller::law_name(cfg.controller.law);

    if (table == "6.1" || table == "7.1") {
      TableOptions o;
      if (!plant.empty()) o.plant = w.plant;
      if (app.count("--dt")) o.dt_s = cc.control_period_s;
      if (app.count("--cycles")) o.cycles = cfg.cycles;
      if (exact_derivs) o.thesis_printed_derivatives = false;
      if (!pid_form.empty()) o.pid_form = pid.form;
      if (!cases.empty()) o.cases = cases;
      o.threads = threads;
      o.progress = !quiet;
      return print_table71(o, as_json);
    }
    if (table == "7.3" || !write_plan.empty()) {
      // The product's law configuration (config/controller.yaml unless --controller-config), the
      // realistic plant with the wearer, the FSR reference; flags and a run file on top.
      Table73Options o;
      o.base = cfg;
      o.base.controller.reference.source = talus::controller::ReferenceSource::Fsr;
      if (grf_scale < 0) o.base.world.grf_scale = 1.0;
      if (stride_cv >= 0) o.stride_cv = stride_cv;
      if (app.count("--cycles")) o.strides = cfg.cycles;
      if (warmup >= 0) o.warmup_strides = warmup;
      if (app.count("--stride")) o.stride_hz = 1.0 / stride;
      o.floor = !no_floor;
      o.floor_options.limit_fill = floor_fill;
      o.plan_fill = no_plan ? 0.0 : plan_fill;
      o.plan_harmonics = plan_harmonics;
      o.headroom_fill = no_plan ? 0.0 : headroom_fill;
      o.headroom_harmonics = headroom_harmonics;
      o.floor_options.step_s = floor_step;
      o.threads = threads;
      o.progress = !quiet;
      if (!write_plan.empty()) {
        // The subject's plan, as Table 7.3 makes it for its rows.
        const double kg = weight > 0 ? weight : kTable73[1].weight_kg;  // the default subject: Table 7.3's subject 2
        if (!quiet)
          std::fprintf(stderr, "stride plan: %.0f kg, %.2f Hz, %.0f %% of the limits ...\n", kg, o.stride_hz,
                       100 * plan_fill);
        o.plan_fill = plan_fill;
        const auto plan = talus::simrun::table73_stride_plan(o, kg, o.stride_hz);
        char head[512];
        std::snprintf(
            head, sizeof head,
            "# Stride plan (docs/controllers.md, \"The stride plan\"): the realistic orthosis with a %.0f kg wearer\n"
            "# (config/plant/sim-sea.yaml) at a %.4f s stride, on %.0f %% of the actuator's current and back-EMF\n"
            "# limits. Written by: talus sim --write-plan FILE --weight %.0f --stride %.8g --plan-fill %g "
            "--plan-harmonics %d\n"
            "# Regenerate it when the plant, the wearer model or the laws' model change.\n",
            kg, 1.0 / o.stride_hz, 100 * plan_fill, kg, 1.0 / o.stride_hz, plan_fill, o.plan_harmonics);
        talus::controller::write_stride_plan(plan, write_plan, head);
        std::printf("%s: %d harmonics, the plan's heel %.3f mm RMS from the reference\n", write_plan.c_str(),
                    plan.heel.harmonics, plan.rms_vs_reference_m * 1e3);
        return 0;
      }
      return print_table73(o, as_json, floor_csv);
    }
    if (table == "7.2") {
      if (plant.empty() && config_path.empty()) w.plant = PlantKind::kRealistic;  // it is an experiment
      if (!app.count("--dt") && config_path.empty() && w.plant == PlantKind::kRealistic) cc.control_period_s = 1e-4;
      return print_table72(cfg, threads, !quiet, as_json);
    }

    const RunResult r = run(cfg);
    if (as_json) {
      std::cout << run_json(r).dump(2) << "\n";
    } else {
      std::printf("law %s, plant %s, reference %s, W %.0f kg, dt %g s: %s\n", talus::controller::law_name(cc.law),
                  to_string(w.plant), talus::controller::to_string(cc.reference.source), w.weight_kg,
                  cc.control_period_s, r.ok ? "ok" : r.failure.c_str());
      std::printf("  %.3f s simulated, %d strides, %.2f s wall\n", r.duration_s, r.cycles, r.wall_time_s);
      if (cc.reference.source == talus::controller::ReferenceSource::Step) {
        std::printf("  step %.3f m: overshoot %.1f %%, 5 %% settling %.0f ms%s\n", cc.reference.step.amplitude_m,
                    r.overshoot_pct, r.settling_time_s * 1e3, r.settled ? "" : " (not settled)");
      } else {
        std::printf("  norm2 %.4f m  (last cycle %.4f m)   max |e| %.3f mm   RMS %.3f mm\n", r.norm2,
                    r.norm2_last_cycle, r.norminf_m * 1e3, r.rms_m * 1e3);
      }
      std::printf("  max |F| %.1f N, RMS F %.1f N, max |i| %.2f A, saturated %.1f %% of ticks\n", r.max_force_n,
                  r.rms_force_n, r.max_current_a, 100 * r.saturated_fraction);
      std::printf(
          "  heel %.1f ... %.1f mm, nut %.1f ... %.1f mm, max |deflection| %.1f mm, max |v_heel| %.2f m/s, "
          "max |i_motor| %.2f A\n",
          r.heel_min_m * 1e3, r.heel_max_m * 1e3, r.transmission_min_m * 1e3, r.transmission_max_m * 1e3,
          r.max_deflection_m * 1e3, r.max_heel_speed_mps, r.max_motor_current_a);
      if (cc.reference.source == talus::controller::ReferenceSource::Fsr)
        std::printf("  heel strikes detected %lld, final stride estimate %.3f s\n",
                    static_cast<long long>(r.heel_strikes_detected), r.final_period_estimate_s);
    }
    return r.ok ? 0 : 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "talus-sim: %s\n", e.what());
    return 1;
  }
}
