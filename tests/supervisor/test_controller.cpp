// talus-test-controller: a small controller for fault-injection tests. Answers every
// SensorSample of one device with an ActuatorCommand (sample_sequence_number = the sample's
// sequence number, MODE_TRACKING) and sends Heartbeats with role ROLE_CONTROLLER, instance =
// the device name, so supervisor tests do not depend on talus-controller.
//
//   --emit normal        a gentle, bounded law: 0.3 A sine at 1 Hz plus a weak pull of the
//                        nut back to where it started (stays far inside every limit)
//   --emit nan           NaN current
//   --emit overcurrent   --current A (default 8 A: over the 5 A command limit, under the
//                        bridge's 15 A plausibility limit, so the bridge clamps and applies it)
//   --emit push-ankle    constant --current A (default 2 A) lifting the heel: plantarflexion
//                        until the ankle passes its angle limit
//
// The fault is emitted from the start with --fault-now, otherwise after SIGUSR1 (the test arms
// on normal output first); SIGUSR2 returns to normal.
#include <signal.h>
#include <unistd.h>

#include <cmath>
#include <iostream>
#include <thread>

#include "talus/bus.hpp"
#include "talus/clock.hpp"
#include "talus/heartbeat.hpp"
#include "talus/process.hpp"

using namespace talus;
using namespace std::chrono_literals;

namespace {
volatile sig_atomic_t g_fault = 0;
void on_usr1(int) { g_fault = 1; }
void on_usr2(int) { g_fault = 0; }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"talus-test-controller: answers every SensorSample; injects faults on SIGUSR1 (tests only)"};
  CommonOptions common;
  add_common_options(app, common);
  std::string device = "left", emit = "normal";
  double current = NAN;
  bool fault_now = false;
  bool healthy = true;
  double answer_delay_ms = 0.0;
  app.add_option("--device", device, "device name of talus.yaml");
  app.add_option("--emit", emit, "fault to inject")
      ->check(CLI::IsMember({"normal", "nan", "overcurrent", "push-ankle"}));
  app.add_option("--current", current, "current of the overcurrent / push-ankle fault [A]");
  app.add_flag("--fault-now", fault_now, "emit the fault from the start");
  app.add_option("--healthy", healthy, "Heartbeat.healthy to report (default true)");
  app.add_option("--answer-delay-ms", answer_delay_ms, "wait this long before answering a sample (a slow law)");
  return run_cli("talus-test-controller", app, argc, argv, [&]() -> int {
    const SystemConfig sys = load_system(common, "talus-test-controller");
    const DeviceConfig* dev = sys.device(device);
    if (!dev) throw config::ConfigError("--device " + device + " is not a device of " + sys.file);
    if (std::isnan(current)) current = emit == "overcurrent" ? 8.0 : 2.0;
    g_fault = fault_now ? 1 : 0;
    struct sigaction sa {};
    sa.sa_handler = on_usr1;
    sigaction(SIGUSR1, &sa, nullptr);
    sa.sa_handler = on_usr2;
    sigaction(SIGUSR2, &sa, nullptr);

    bus::Participant participant(sys, "talus-test-controller");
    auto samples = participant.reader(topics::sensor_sample(dev->id));
    auto commands = participant.writer(topics::actuator_command(dev->id));
    HeartbeatPublisher heartbeat(participant, msg::ROLE_CONTROLLER, device);
    msg::SensorSample s;
    msg::ActuatorCommand c;
    c.device_id(dev->id);
    c.law(msg::LAW_PID);
    c.mode(msg::MODE_TRACKING);
    uint64_t seq = 0;
    bool have_origin = false;
    double x1_origin = 0.0;
    while (!shutdown_requested()) {
      if (samples->wait(20ms)) {
        while (samples->take(s)) {
          if (!have_origin) {
            x1_origin = s.transmission_position_m();
            have_origin = true;
          }
          double i = 0.0;
          if (!g_fault || emit == "normal") {
            const double t = static_cast<double>(s.hw_time_ns()) * 1e-9;
            i = 0.3 * std::sin(2.0 * M_PI * t) + 50.0 * (x1_origin - s.transmission_position_m());
            i = std::fmax(-1.0, std::fmin(1.0, i));
          } else if (emit == "nan") {
            i = std::nan("");
          } else {
            i = current;  // overcurrent, push-ankle
          }
          if (answer_delay_ms > 0)
            std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(answer_delay_ms));
          c.sequence_number(++seq);
          c.sample_sequence_number(s.sequence_number());
          c.sample_hw_time_ns(s.hw_time_ns());
          c.publish_time_ns(realtime_ns());
          c.motor_current_a(i);
          commands->write(c);
        }
      }
      if (heartbeat.due()) {
        heartbeat.tick(healthy,
                       std::string("test controller, ") + (g_fault ? "emitting " + emit : std::string("normal")), 0,
                       nullptr, nullptr);
      }
    }
    return 0;
  });
}
