// talus-udp-emulator: behaves like the orthosis's FPGA on the UDP link (docs/udp-frames.md),
// with the simulated series-elastic orthosis behind it. Ticks at --rate-hz on
// talus::PeriodicLoop, streams SensorFrames to the bridge, applies the bridge's CommandFrames,
// zeroes the current by its own watchdog, and injects frame faults on request. Prints its
// counters ("talus-udp-emulator counters: key=value ...") on stdout at exit.
#include <spdlog/spdlog.h>

#include <iostream>

#include "talus/clock.hpp"
#include "talus/gait/gait_clock.hpp"
#include "talus/loop.hpp"
#include "talus/process.hpp"
#include "udp_device.hpp"

using namespace talus;

int main(int argc, char** argv) {
  CLI::App app{"talus-udp-emulator: an FPGA-like UDP device around the simulated series-elastic orthosis"};
  emulator::DeviceOptions o;
  bridge::SimSeaOptions sim;
  std::string log_level = "info", preset = "realistic";
  double rate_hz = 1000.0, watchdog_ms = 10.0, weight_kg = 80.0, stride_period_s = 1.0, duration_s = 0.0;
  uint64_t ticks = 0, seed = 1;
  app.add_option("--bind-address", o.bind_address, "IPv4 address the device receives commands on")
      ->capture_default_str();
  app.add_option("--port", o.port, "command port (bridge.yaml udp.device_port)")->capture_default_str();
  app.add_option("--bridge-address", o.bridge_address, "bridge IPv4 address (commands from elsewhere are refused)")
      ->capture_default_str();
  app.add_option("--bridge-port", o.bridge_port, "bridge port (bridge.yaml udp.bind_port)")->capture_default_str();
  app.add_option("--rate-hz", rate_hz, "device tick rate")->check(CLI::Range(10.0, 10000.0))->capture_default_str();
  app.add_option("--watchdog-ms", watchdog_ms, "zero current when no applicable command came for this long")
      ->check(CLI::Range(0.1, 10000.0))
      ->capture_default_str();
  app.add_option("--max-command-age", o.max_command_age, "a command must answer one of the last N frames")
      ->check(CLI::Range(1u, 1000u))
      ->capture_default_str();
  app.add_option("--ticks", ticks, "stop after this many ticks (0: until SIGINT/SIGTERM)");
  app.add_option("--duration", duration_s, "stop after this many seconds");
  app.add_option("--preset", preset, "plant preset")
      ->check(CLI::IsMember({"thesis", "realistic"}))
      ->capture_default_str();
  app.add_option("--subject-weight-kg", weight_kg, "subject weight (ground reaction)")
      ->check(CLI::Range(20.0, 200.0))
      ->capture_default_str();
  app.add_option("--stride-period-s", stride_period_s, "stride period")
      ->check(CLI::Range(0.5, 2.0))
      ->capture_default_str();
  app.add_option("--seed", seed, "sensor noise seed")->capture_default_str();
  app.add_option("--estop-file", sim.estop_file, "hardware e-stop input: active while this file exists");
  auto& f = o.faults;
  app.add_option("--drop-every", f.drop_every, "do not send every N-th frame");
  app.add_option("--truncate-every", f.truncate_every, "send every N-th frame 8 bytes short");
  app.add_option("--bad-version-every", f.bad_version_every, "send every N-th frame with version 2 (valid CRC)");
  app.add_option("--corrupt-every", f.corrupt_every, "flip a payload byte of every N-th frame");
  app.add_option("--reorder-every", f.reorder_every, "send every N-th frame after the next one (N >= 2)");
  app.add_option("--duplicate-every", f.duplicate_every, "send every N-th frame twice");
  app.add_option("--log-level", log_level, "trace|debug|info|warn|error|critical|off")->capture_default_str();

  return run_cli("talus-udp-emulator", app, argc, argv, [&]() -> int {
    init_logging("talus-udp-emulator", log_level);
    o.watchdog_ns = static_cast<int64_t>(watchdog_ms * 1e6);
    sim.period_s = 1.0 / rate_hz;
    sim.world.sim = preset == "thesis" ? sim::sea_thesis_preset() : sim::sea_realistic_preset();
    sim.world.sim.sensors.seed = seed;
    sim.world.disturbance.weight_kg = weight_kg;
    sim.world.strides = gait::StrideSchedule::constant(stride_period_s);
    emulator::UdpDevice device(o, sim);

    const int64_t period_ns = static_cast<int64_t>(1e9 / rate_hz);
    const int64_t end_ns = duration_s > 0 ? monotonic_ns() + static_cast<int64_t>(duration_s * 1e9) : 0;
    PeriodicLoop loop(period_ns);
    spdlog::info("{} preset at {:.0f} Hz{}", preset, rate_hz, ticks ? fmt::format(", {} ticks", ticks) : "");
    loop.run(
        [&] {
          const int64_t now = monotonic_ns();
          device.tick(now);
          if (ticks && device.counters().ticks >= ticks) return false;
          return !(end_ns && now >= end_ns);
        },
        [] { return !shutdown_requested(); });
    device.finish(monotonic_ns());
    const auto& s = loop.stats();
    spdlog::info("stopped after {} ticks; loop overruns {}, jitter p99 {:.1f} us", device.counters().ticks, s.overruns,
                 s.jitter.percentile(99) / 1e3);
    std::cout << "talus-udp-emulator counters: " << device.summary() << std::endl;
    return 0;
  });
}
