// talus-bench-laws: per-step cost of the control laws and of one offline rig tick, with Google
// Benchmark (./talus bench runs it; `--benchmark_format=json` for machines). Asserts nothing.
//   DeviceAnswer/<law>    what talus-controller runs per sample: DeviceController::answer
//                         (reference, law, force -> current, slew and ramp window) on the
//                         shipped controller.yaml, fed by the simulated plant (plant untimed)
//   AdaptiveAnswer/q      the same for the adaptive law (thesis eq. 4.21, observer eq. 4.9-4.10,
//                         adaptation eq. 4.22) with q = 1, 2, 3 disturbance frequencies
//   RigTick/<law>         one whole offline tick: plant + sensors, the answer, the OutputGate:
//                         its inverse is the offline simulator's throughput (sim s per wall s)
#include <benchmark/benchmark.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <memory>

#include "bridge_config.hpp"
#include "bridge_tick.hpp"
#include "controller_config.hpp"
#include "device_controller.hpp"
#include "talus/system_config.hpp"

using namespace talus;

namespace {

std::string config_dir() {
  const char* d = std::getenv("TALUS_CONFIG_DIR");
  return d && *d ? d : default_config_dir();
}

// One device's software offline, as tests/arming composes it.
struct Rig {
  explicit Rig(msg::ControlLaw law, int q = 0) {
    const std::string dir = config_dir();
    SystemConfig sys = load_system_config(dir + "/talus.yaml");
    const bool cable = law == msg::LAW_SWITCHED_CABLE;
    if (cable) sys.devices.front().kind = msg::DEVICE_KIND_CABLE;
    bc = bridge::load_bridge_config(dir + "/bridge.yaml", sys, "", cable ? "sim-cable" : "sim-sea");
    const char* name = cable ? "switched-cable" : law == msg::LAW_PID ? "pid" : "adaptive";
    cc = controller::load_controller_config(dir + "/controller.yaml", sys, "", name);
    if (q > 0 && q != cc.adaptive.observer.q) {
      // q disturbance frequencies: 2q+1 observer poles near the shipped ones, theta_hat(0) for
      // the harmonics of a 1 s stride (as controller.yaml theta_prior_period_s does for q = 1).
      const double poles[] = {-22.0, -19.0, -20.0, -21.0, -18.0, -23.0, -17.0};
      cc.adaptive.observer.q = q;
      cc.adaptive.observer.poles_radps.assign(poles, poles + 2 * q + 1);
      cc.adaptive.theta_prior_omegas_radps.clear();
      for (int k = 1; k <= q; ++k) cc.adaptive.theta_prior_omegas_radps.push_back(2.0 * M_PI * k);
    }
    backend = bridge::make_backend(bc);
    bridge::GateParams gp = bc.gate;
    gp.assume_armed_for_tests = true;
    gate = std::make_unique<bridge::OutputGate>(bc.device.id, gp);
    ctl = std::make_unique<controller::DeviceController>(cc, cc.law);
  }
  void read() {
    ++k;
    backend->read(s);
    bridge::stamp_sample(s, bc.device.id, k, last, *gate, *backend, 0);
  }
  void answer() { a = ctl->answer(s, true, st); }
  void apply() {
    const int64_t now = static_cast<int64_t>(k) * bc.period_ns;
    controller::fill_answer(cc.device.id, s, k, ctl->law(), a, ctl->fault_reason(), s.hw_time_ns(), c, st);
    gate->on_command(bridge::command_input(c, now));
    last = gate->decide(now, k, s.hw_estop_active());
    backend->write(bridge::ActuatorFrame{last.current_a, last.gate == msg::GATE_OPEN});
  }
  bridge::BridgeConfig bc;
  controller::ControllerConfig cc;
  std::unique_ptr<bridge::Backend> backend;
  std::unique_ptr<bridge::OutputGate> gate;
  std::unique_ptr<controller::DeviceController> ctl;
  msg::SensorSample s;
  msg::ActuatorCommand c;
  msg::ControllerState st;
  controller::Answer a;
  bridge::GateDecision last{};
  uint64_t k = 0;
};

msg::ControlLaw law_of(int64_t i) {
  return i == 0 ? msg::LAW_ADAPTIVE_BACKSTEPPING : i == 1 ? msg::LAW_PID : msg::LAW_SWITCHED_CABLE;
}
const char* label_of(int64_t i) { return i == 0 ? "adaptive" : i == 1 ? "pid" : "switched-cable"; }

void DeviceAnswer(benchmark::State& state) {
  Rig rig(law_of(state.range(0)));
  for (auto _ : state) {
    rig.read();
    const auto t0 = std::chrono::steady_clock::now();
    rig.answer();
    const auto t1 = std::chrono::steady_clock::now();
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
    rig.apply();
  }
  state.SetLabel(label_of(state.range(0)));
  state.counters["faulted"] = rig.ctl->faulted();
}
// A fixed count: only the answer is timed, so reaching --benchmark_min_time of it took ~40 times
// as long in untimed plant steps (minutes for the six of them); 20 000 answers are 20 s of gait.
BENCHMARK(DeviceAnswer)->DenseRange(0, 2)->UseManualTime()->Iterations(20000)->Unit(benchmark::kMicrosecond);

// The adaptive law with q = 1, 2, 3 disturbance frequencies (dimension 2q+1 of eq. 4.9-4.22).
void AdaptiveAnswer(benchmark::State& state) {
  Rig rig(msg::LAW_ADAPTIVE_BACKSTEPPING, static_cast<int>(state.range(0)));
  for (auto _ : state) {
    rig.read();
    const auto t0 = std::chrono::steady_clock::now();
    rig.answer();
    const auto t1 = std::chrono::steady_clock::now();
    state.SetIterationTime(std::chrono::duration<double>(t1 - t0).count());
    rig.apply();
  }
  state.SetLabel("adaptive q=" + std::to_string(state.range(0)));
  state.counters["faulted"] = rig.ctl->faulted();
}
BENCHMARK(AdaptiveAnswer)->DenseRange(1, 3)->UseManualTime()->Iterations(20000)->Unit(benchmark::kMicrosecond);

void RigTick(benchmark::State& state) {
  Rig rig(law_of(state.range(0)));
  for (auto _ : state) {
    rig.read();
    rig.answer();
    rig.apply();
  }
  state.SetLabel(label_of(state.range(0)));
  state.counters["faulted"] = rig.ctl->faulted();
}
BENCHMARK(RigTick)->DenseRange(0, 2)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
