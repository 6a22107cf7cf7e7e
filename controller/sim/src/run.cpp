#include "talus/simrun/run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <memory>

#include "device_controller.hpp"
#include "talus/adaptive/backstepping_law.hpp"
#include "talus/bridge/sim_sea_backend.hpp"
#include "talus/laws/force_to_current.hpp"
#include "talus/laws/step_reference.hpp"

namespace talus::simrun {

const char* to_string(PlantKind p) {
  switch (p) {
    case PlantKind::kThesis:
      return "thesis";
    case PlantKind::kRealistic:
      return "realistic";
    case PlantKind::kEuler:
      return "euler";
  }
  return "?";
}

bool parse(const char* s, PlantKind& out) {
  for (const auto p : {PlantKind::kThesis, PlantKind::kRealistic, PlantKind::kEuler}) {
    if (std::strcmp(s, to_string(p)) == 0) return out = p, true;
  }
  return false;
}

controller::ControllerConfig thesis_controller(int q) {
  controller::ControllerConfig c;
  c.law = msg::LAW_PID;
  c.control_period_s = 1e-5;  // Appendix C dt; the plant integrates inside
  c.reference.source = controller::ReferenceSource::SimTruth;
  c.reference.step = laws::StepReferenceParams{0.0, 0.01, 0.2};
  c.adaptive = adaptive::thesis_params(q);
  // The law's current as it asks for it: no slew limit, no arming ramp, no spring guard (the thesis
  // simulation has none; talus-controller's come from controller.yaml's `output:`).
  c.output.slew_a_per_s = std::numeric_limits<double>::infinity();
  c.output.arming_ramp_s = 0.0;
  c.output.spring_guard_m = 0.0;
  return c;
}

world::SeaWorldParams world_params(const RunConfig& c) {
  const WorldConfig& wc = c.world;
  const auto& cc = c.controller;
  world::SeaWorldParams w;
  w.sim = wc.plant == PlantKind::kRealistic ? sim::sea_realistic_preset() : sim::sea_thesis_preset();
  auto& pl = w.sim.plant;
  pl.transmission_mass_kg = cc.model.plant.m1_kg;
  pl.heel_mass_kg = cc.model.plant.m2_kg;
  pl.spring_stiffness_n_per_m = cc.model.plant.k_npm;
  pl.gravity_mps2 = cc.model.plant.g_mps2;
  auto apply = [](int v, bool& field) {
    if (v >= 0) field = v != 0;
  };
  const auto& o = wc.layers;
  apply(o.motor, pl.layers.motor);
  apply(o.screw, pl.layers.screw);
  apply(o.friction, pl.layers.friction);
  apply(o.end_stops, pl.layers.end_stops);
  apply(o.wearer, pl.layers.wearer);
  apply(o.noise, w.sim.sensors.noise);
  apply(o.quantization, w.sim.sensors.quantization);
  apply(o.estimate_velocities, w.sim.sensors.estimate_velocities);
  w.sim.sensors.seed = wc.seed;
  pl.drive.current_limit_a = cc.actuator.current_limit_a;
  const double dt = cc.control_period_s;
  if (wc.plant == PlantKind::kEuler) {
    pl.integrator = sim::SeaIntegrator::AppendixCEuler;  // one step per control period, as Appendix C
    pl.internal_rate_hz = 1.0 / dt;
  } else {
    // At least 100 kHz and an integer number of substeps per control period.
    pl.internal_rate_hz = std::max(pl.internal_rate_hz, 1.0 / dt);
  }
  const bool step = cc.reference.source == controller::ReferenceSource::Step;
  w.strides = wc.strides;
  w.disturbance.weight_kg = wc.weight_kg;
  w.disturbance.grf_scale = wc.grf_scale;
  w.disturbance.swing_force_n = wc.swing_force_n;
  w.disturbance_on = wc.disturbance && !step;
  w.disturbance_sampling = world::SeaWorldParams::DisturbanceSampling::PerStep;  // as Appendix C per tick
  w.wearer_stiffness_npm = wc.wearer_stiffness_npm;
  w.wearer_damping_nspm = wc.wearer_damping_nspm;
  w.arch_fsr_peak_n = wc.arch_fsr_peak_n;
  w.start_at_rest = wc.start_at_rest;
  if (step) w.rest_heel_m = cc.reference.step.base_m;
  return w;
}

namespace {

class Csv {
 public:
  explicit Csv(const std::string& path) {
    if (path.empty()) return;
    f_ = std::fopen(path.c_str(), "w");
    if (!f_) throw std::runtime_error("cannot open " + path);
    std::fputs(
        "t_s,stride,phase,period_s,ref_z_m,ref_dz_mps,ref_d2z_mps2,ref_d3z_mps3,ref_d4z_mps4,"
        "x1_m,v1_mps,x2_m,v2_mps,meas_x1_m,meas_v1_mps,meas_x2_m,meas_v2_mps,e_m,"
        "force_cmd_n,force_applied_n,current_cmd_a,saturated,disturbance_n,d_hat_n,"
        "arch_load_n,arch_load_est_n,heel_strike,period_est_s,motor_current_a,motor_voltage_v,target_z_m,"
        "current_limit_a\n",
        f_);
  }
  ~Csv() {
    if (f_) std::fclose(f_);
  }
  explicit operator bool() const { return f_ != nullptr; }
  FILE* get() { return f_; }

 private:
  FILE* f_ = nullptr;
};

double total_duration(const RunConfig& c) {
  if (c.duration_s > 0.0) return c.duration_s;
  if (c.controller.reference.source == controller::ReferenceSource::Step) {
    return c.controller.reference.step.step_time_s + 0.8;
  }
  double d = 0.0;
  for (int k = 0; k < c.cycles; ++k) d += c.world.strides.period(k);
  return d;
}

// The law as talus-controller builds it, with the actuator stage a force-input plant needs:
// such a plant has no motor, so the force is limited by force_limit_n (0: not at all), not by
// the drive's current limit.
controller::ControllerConfig law_config(const RunConfig& cfg, bool force_input) {
  controller::ControllerConfig c = cfg.controller;
  if (force_input) {
    c.actuator.current_limit_a = 1.0;
    c.actuator.current_limit_a = cfg.force_limit_n > 0.0 ? cfg.force_limit_n / laws::force_limit_n(c.actuator)
                                                         : std::numeric_limits<double>::infinity();
  }
  return c;
}

}  // namespace

RunResult run(const RunConfig& cfg) {
  const auto wall0 = std::chrono::steady_clock::now();
  RunResult res;
  const double dt = cfg.controller.control_period_s;
  const double duration = total_duration(cfg);
  // Enough ticks to reach the end of the last stride even when it falls between ticks.
  const auto n_ticks = static_cast<std::int64_t>(std::ceil(duration / dt - 1e-6));
  const bool step_mode = cfg.controller.reference.source == controller::ReferenceSource::Step;
  const bool fsr = cfg.controller.reference.source == controller::ReferenceSource::Fsr;

  world::SeaWorld world(world_params(cfg));
  const controller::ControllerConfig lc = law_config(cfg, world.force_input());
  // As talus-controller and --rig answer a sample: enabled from the first tick, so the law starts
  // from the measured state (DeviceController restarts it on enabling).
  controller::DeviceController law(lc, lc.law);
  const double weightless_n = lc.model.weightless_force_n();
  msg::SensorSample s;
  msg::ControllerState st;
  laws::StepMetricsState step_state;
  Csv csv(cfg.csv_path);

  const std::size_t delay_n = static_cast<std::size_t>(std::max(0, cfg.actuator_delay_ticks));
  std::vector<double> delayed(std::max<std::size_t>(1, delay_n), 0.0);
  double sum_e2 = 0.0, sum_e2_cycle = 0.0, last_cycle_e2 = 0.0;
  double sum_e2_rms = 0.0, sum_f2 = 0.0, sum_tracked2 = 0.0, sum_bound2 = 0.0, sum_gait2 = 0.0;
  std::int64_t n_rms = 0, n_sat = 0, n_sat_rms = 0;
  std::array<std::int64_t, 10> n_sat_tenth{};
  uint32_t strikes = 0;
  res.strides.reserve(static_cast<std::size_t>(duration / 0.4) + 8);
  StrideStats cur{0.0, world.gait().period_s, 0.0, 0.0};
  std::int64_t cur_n = 0;
  const std::int64_t progress_every = std::max<std::int64_t>(1, n_ticks / 10);

  for (std::int64_t i = 0; i < n_ticks; ++i) {
    const gait::GaitPhase g = world.gait();
    // Bridge: the sample of this tick (talus-bridge's sim-sea backend fills it the same way).
    const sim::SeaSensorFrame& f = world.sample(dt);
    bridge::fill_sample(world, f, s);
    // Controller: its law answers the sample (talus-controller's on_sample()), always enabled.
    const controller::Answer a = law.answer(s, true, st);
    const laws::HeelReference& ref = a.out.reference;
    const double law_force_n = st.force_command_n() + weightless_n;  // F of eq. 4.21 / 4.26
    const double current_cmd = world.force_input() ? 0.0 : a.out.current_a;
    const bool strike = st.stride_count() != strikes;
    strikes = st.stride_count();

    const sim::SeaTruth& tr = world.truth();
    const double e = tr.x2_m - st.reference();
    if (i == 0) {
      res.heel_min_m = res.heel_max_m = tr.x2_m;
      res.transmission_min_m = res.transmission_max_m = tr.x1_m;
    }
    res.heel_min_m = std::min(res.heel_min_m, tr.x2_m);
    res.heel_max_m = std::max(res.heel_max_m, tr.x2_m);
    res.transmission_min_m = std::min(res.transmission_min_m, tr.x1_m);
    res.transmission_max_m = std::max(res.transmission_max_m, tr.x1_m);
    res.max_deflection_m = std::max(res.max_deflection_m, std::abs(tr.x2_m - tr.x1_m));
    res.max_heel_speed_mps = std::max(res.max_heel_speed_mps, std::abs(tr.v2_mps));
    res.max_motor_current_a = std::max(res.max_motor_current_a, std::abs(tr.motor_current_a));

    if (csv && i % cfg.csv_every == 0) {
      std::fprintf(csv.get(),
                   "%.7f,%lld,%.6f,%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,"
                   "%.6g,%.6g,%.6g,%d,%.6g,%.6g,%.5g,%.5g,%d,%.6f,%.6g,%.6g,%.9g,%.4g\n",
                   g.time_s, static_cast<long long>(g.stride_index), g.phase, g.period_s, ref.z_m, ref.dz_mps,
                   ref.d2z_mps2, ref.d3z_mps3, ref.d4z_mps4, tr.x1_m, tr.v1_mps, tr.x2_m, tr.v2_mps,
                   s.transmission_position_m(), s.transmission_velocity_mps(), s.heel_position_m(),
                   s.heel_velocity_mps(), e, law_force_n, a.out.force_n, current_cmd, a.out.saturated ? 1 : 0,
                   world.heel_load_now_n(), st.disturbance_estimate(), world.arch_load_n(), f.arch_load_estimate_n,
                   strike ? 1 : 0, st.stride_period_s(), tr.motor_current_a, tr.motor_voltage_v, st.reference(),
                   lc.actuator.current_limit_a);
    }

    if (law.faulted() || !std::isfinite(e) || std::abs(e) > kDivergenceLimitM) {
      res.ok = false;
      res.failure =
          law.faulted() ? "law fault: " + law.fault_reason() : (!std::isfinite(e) ? "non-finite state" : "diverged");
      res.failure += " at t=" + std::to_string(g.time_s);
      res.ticks = i;
      break;
    }

    // Metrics (error against the reference the law was given, true heel position).
    const double e2 = e * e;
    sum_e2 += e2;
    sum_e2_cycle += e2;
    res.norminf_m = std::max(res.norminf_m, std::abs(e));
    if (g.stride_index >= cfg.warmup_strides) {
      sum_e2_rms += e2;
      const double et = tr.x2_m - ref.z_m, eb = ref.z_m - st.reference();
      sum_tracked2 += et * et;
      sum_bound2 += eb * eb;
      const double eg = tr.x2_m - world.wearer_gait_z_m();
      sum_gait2 += eg * eg;
      n_sat_rms += a.out.saturated;
      if (a.out.saturated)
        ++n_sat_tenth[std::min<std::size_t>(9, static_cast<std::size_t>(10.0 * std::max(0.0, g.phase)))];
      ++n_rms;
    }
    cur.max_abs_m = std::max(cur.max_abs_m, std::abs(e));
    cur.rms_m += e2;
    ++cur_n;
    sum_f2 += law_force_n * law_force_n;
    res.max_force_n = std::max(res.max_force_n, std::abs(law_force_n));
    res.max_current_a = std::max(res.max_current_a, std::abs(current_cmd));
    n_sat += a.out.saturated;
    if (strike) ++res.heel_strikes_detected;
    res.final_period_estimate_s = fsr ? st.stride_period_s() : g.period_s;
    if (step_mode) laws::step_metrics_update(cfg.controller.reference.step, step_state, g.time_s, tr.x2_m);

    // Actuator: the applied force (force-input plants) or the current over the next period.
    double u = world.force_input() ? a.out.force_n : a.out.current_a;
    if (cfg.actuator_delay_ticks > 0) {
      // FIFO of the last commands: the plant gets the one from actuator_delay_ticks periods ago.
      std::swap(u, delayed[static_cast<std::size_t>(i) % delayed.size()]);
    }
    world.step(u, dt);
    if (world.gait().stride_index != g.stride_index) {
      cur.rms_m = std::sqrt(cur.rms_m / std::max<std::int64_t>(1, cur_n));
      res.strides.push_back(cur);
      cur = StrideStats{world.gait().time_s, world.gait().period_s, 0.0, 0.0};
      cur_n = 0;
      last_cycle_e2 = sum_e2_cycle;
      sum_e2_cycle = 0.0;
    }
    res.ticks = i + 1;
    if (cfg.progress && (i + 1) % progress_every == 0) {
      std::fprintf(stderr, "[%s] %3d%%  t=%.2f s\n", cfg.label.c_str(), static_cast<int>(100 * (i + 1) / n_ticks),
                   world.gait().time_s);
    }
  }
  res.duration_s = res.ticks * dt;
  res.cycles = static_cast<int>(res.strides.size());
  const int norm_cycles = std::max(1, res.cycles);
  res.norm2 = std::sqrt(sum_e2) / norm_cycles;
  res.norm2_last_cycle = std::sqrt(res.cycles > 0 ? last_cycle_e2 : sum_e2);
  res.rms_m = n_rms > 0 ? std::sqrt(sum_e2_rms / static_cast<double>(n_rms)) : 0.0;
  res.rms_tracked_m = n_rms > 0 ? std::sqrt(sum_tracked2 / static_cast<double>(n_rms)) : 0.0;
  res.rms_bound_m = n_rms > 0 ? std::sqrt(sum_bound2 / static_cast<double>(n_rms)) : 0.0;
  res.rms_vs_gait_m = n_rms > 0 ? std::sqrt(sum_gait2 / static_cast<double>(n_rms)) : 0.0;
  res.phase_at_detection = fsr ? law.phase_at_detection() : std::numeric_limits<double>::quiet_NaN();
  res.saturated_fraction_after_warmup = n_rms > 0 ? static_cast<double>(n_sat_rms) / static_cast<double>(n_rms) : 0.0;
  for (std::size_t k = 0; k < n_sat_tenth.size(); ++k)
    res.saturated_by_tenth[k] = n_rms > 0 ? static_cast<double>(n_sat_tenth[k]) / static_cast<double>(n_rms) : 0.0;
  res.rms_force_n = res.ticks > 0 ? std::sqrt(sum_f2 / static_cast<double>(res.ticks)) : 0.0;
  res.saturated_fraction = res.ticks > 0 ? static_cast<double>(n_sat) / static_cast<double>(res.ticks) : 0.0;
  if (step_mode) {
    const auto& sp = cfg.controller.reference.step;
    const auto m = laws::step_metrics_result(sp, step_state, world.truth().x2_m);
    res.overshoot_pct = m.overshoot_pct;
    res.settling_time_s = m.settling_time_s;
    // Settled = inside the band for the last 100 ms at least (a limit cycle that happens to be
    // inside at the final sample does not count).
    res.settled = m.settled && (res.duration_s - sp.step_time_s - m.settling_time_s) >= 0.1;
  }
  res.wall_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace talus::simrun
