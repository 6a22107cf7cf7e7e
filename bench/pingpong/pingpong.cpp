// talus-bench-pingpong: the transport's own floor for ./talus bench. Two processes exchange the
// closed loop's messages and nothing else: `ping` publishes a SensorSample every period (the
// bridge's PeriodicLoop) and waits for the ActuatorCommand answering it the way the bridge does
// (ReaderBase::wait on the command reader, up to --wait-ms); `pong` waits for samples the way
// the controller does and answers the newest at once, without a law. Same types (payload
// sizes), same XML QoS profiles (sensor / command), same participant and transports as the
// real processes (bus::Participant from config/talus.yaml), on their own topic names.
// ping writes its numbers with --stats-json; asserts nothing.
#include <algorithm>

#include <spdlog/spdlog.h>

#include "talus/bus.hpp"
#include "talus/clock.hpp"
#include "talus/loop.hpp"
#include "talus/process.hpp"
#include "talus/realtime.hpp"
#include "talus/run_stats.hpp"

using namespace talus;

namespace {

const Topic<msg::SensorSample> kPing{"talus/bench/ping", QosClass::Sensor};
const Topic<msg::ActuatorCommand> kPong{"talus/bench/pong", QosClass::Command};

int run_pong(const SystemConfig& sys, double seconds, const RealtimeSettings& rt) {
  prepare_middleware_threads(rt);  // as the controller: DDS threads below the answering thread
  bus::Participant participant(sys, "talus-bench-pong");
  apply_loop_realtime(rt);
  auto samples = participant.reader(kPing);
  auto commands = participant.writer(kPong);
  msg::SensorSample s;
  msg::ActuatorCommand c;
  uint64_t answered = 0;
  const int64_t end = seconds > 0 ? monotonic_ns() + static_cast<int64_t>(seconds * 1e9) : 0;
  while (!shutdown_requested() && (end == 0 || monotonic_ns() < end)) {
    if (!samples->wait(std::chrono::milliseconds(100))) continue;
    bool got = false;
    while (samples->take(s)) got = true;
    if (!got) continue;
    c.device_id(s.device_id());
    c.sequence_number(++answered);
    c.sample_sequence_number(s.sequence_number());
    c.sample_hw_time_ns(s.hw_time_ns());
    c.motor_current_a(0.0);
    c.publish_time_ns(realtime_ns());
    commands->write(c);
  }
  spdlog::info("pong: answered {} samples", answered);
  return 0;
}

// What both loops report: how many ticks in how long, and how late they woke.
nlohmann::json loop_json(const char* process, int64_t period_ns, int64_t start_ns, uint64_t ticks,
                         const PeriodicLoop& loop) {
  const double elapsed = static_cast<double>(monotonic_ns() - start_ns) * 1e-9;
  return {{"process", process},
          {"period_ns", period_ns},
          {"elapsed_s", elapsed},
          {"ticks", ticks},
          {"ticks_per_s", static_cast<double>(ticks) / elapsed},
          {"deadline_misses", loop.stats().overruns},
          {"tick_jitter", histogram_json(loop.stats().jitter)}};
}

int run_ping(const SystemConfig& sys, double seconds, double rate_hz, double wait_ms, const RealtimeSettings& rt,
             const std::string& stats_json) {
  prepare_middleware_threads(rt);  // as the bridge: DDS threads below the loop thread
  bus::Participant participant(sys, "talus-bench-ping");
  apply_loop_realtime(rt);
  auto samples = participant.writer(kPing);
  auto commands = participant.reader(kPong);
  // Until the pong is matched both ways a ping would go unanswered: not the floor.
  const int64_t match_deadline = monotonic_ns() + 20'000'000'000LL;
  while (!shutdown_requested() && (samples->status().matched == 0 || commands->status().matched == 0)) {
    if (monotonic_ns() > match_deadline) throw std::runtime_error("ping: no pong matched within 20 s");
    sleep_or_shutdown(std::chrono::milliseconds(10));
  }
  sleep_or_shutdown(std::chrono::milliseconds(500));  // let discovery settle (both directions)
  msg::SensorSample s;
  msg::ActuatorCommand c;
  s.device_id(msg::DEVICE_LEFT);
  LatencyHistogram latency;
  uint64_t seq = 0, late = 0;
  const int64_t period = static_cast<int64_t>(1e9 / rate_hz), wait_ns = static_cast<int64_t>(wait_ms * 1e6);
  const int64_t start = monotonic_ns(), end = start + static_cast<int64_t>(seconds * 1e9);
  PeriodicLoop loop(period, 50);
  loop.run(
      [&] {
        s.sequence_number(++seq);
        s.hw_time_ns(monotonic_ns());
        s.publish_time_ns(realtime_ns());
        const int64_t published = monotonic_ns();
        samples->write(s);
        bool answered = false;
        int64_t received = 0;
        for (;;) {
          while (commands->take(c)) {
            if (c.sample_sequence_number() == seq) {
              answered = true;
              received = monotonic_ns();
            }
          }
          const int64_t left = published + wait_ns - monotonic_ns();
          if (answered || left <= 0) break;
          commands->wait(std::chrono::nanoseconds(left));
        }
        if (answered) latency.record(received - published);
        else ++late;
        return monotonic_ns() < end;
      },
      [] { return !shutdown_requested(); });
  nlohmann::json j = loop_json("talus-bench-pingpong", period, start, seq, loop);
  j["answers_late"] = late;
  j["closed_loop"] = histogram_json(latency);
  if (!stats_json.empty()) write_json_file(stats_json, j);
  spdlog::info("ping: {} pings, {} unanswered within {} ms, p50 {:.1f} us, p99 {:.1f} us", seq, late, wait_ms,
               latency.percentile(50) * 1e-3, latency.percentile(99) * 1e-3);
  return 0;
}

// The platform's own deadline floor: the bridge's PeriodicLoop at its priority with nothing in
// the tick (no DDS, no work). Its misses are what the machine and kernel give any 1 kHz loop.
int run_idle(double seconds, double rate_hz, const RealtimeSettings& rt, const std::string& stats_json) {
  apply_loop_realtime(rt);
  const int64_t period = static_cast<int64_t>(1e9 / rate_hz);
  const int64_t start = monotonic_ns(), end = start + static_cast<int64_t>(seconds * 1e9);
  uint64_t ticks = 0;
  PeriodicLoop loop(period, 50);
  loop.run(
      [&] {
        ++ticks;
        return monotonic_ns() < end;
      },
      [] { return !shutdown_requested(); });
  const nlohmann::json j = loop_json("talus-bench-pingpong idle", period, start, ticks, loop);
  if (!stats_json.empty()) write_json_file(stats_json, j);
  spdlog::info("idle loop: {} ticks, {} deadline misses", ticks, loop.stats().overruns);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"talus-bench-pingpong: a raw Fast DDS ping-pong with the closed loop's types, QoS and wait path"};
  CommonOptions common;
  add_common_options(app, common);
  std::string role, stats_json;
  double seconds = 10, rate_hz = 1000, wait_ms = 0.5;
  RealtimeSettings rt;
  std::string realtime = "off";
  app.add_option("role", role, "ping | pong | idle (the periodic loop alone, no DDS)")
      ->required()
      ->check(CLI::IsMember({"ping", "pong", "idle"}));
  app.add_option("--seconds", seconds, "how long to ping (pong: stop after, 0 = until signalled)");
  app.add_option("--rate", rate_hz, "pings per second")->check(CLI::Range(1.0, 10000.0));
  app.add_option("--wait-ms", wait_ms, "how long ping waits for each answer (bridge.yaml mode.command_wait_ms)");
  app.add_option("--realtime", realtime,
                 "off | auto | on: the loop thread at SCHED_FIFO (ping --priority, pong 5 below), its DDS threads 10 "
                 "below it, as bridge.yaml and controller.yaml realtime (auto: where permitted)")
      ->check(CLI::IsMember({"off", "auto", "on"}));
  app.add_option("--priority", rt.priority, "SCHED_FIFO priority")->check(CLI::Range(1, 99));
  app.add_option("--cpu", rt.cpu, "pin ping's loop thread to this CPU");
  app.add_option("--stats-json", stats_json, "ping: write the numbers to this file");
  return run_cli("talus-bench-pingpong", app, argc, argv, [&]() -> int {
    const SystemConfig sys = load_system(common, "talus-bench-pingpong");
    rt.sched_fifo = realtime == "on"     ? RealtimeSettings::Fifo::On
                    : realtime == "auto" ? RealtimeSettings::Fifo::Auto
                                         : RealtimeSettings::Fifo::Off;
    if (role == "pong") rt.priority = std::max(2, rt.priority - 5);  // the controller's place below the bridge
    rt.middleware_priority = std::max(1, rt.priority - 10);
    if (role == "idle") return run_idle(seconds, rate_hz, rt, stats_json);
    return role == "pong" ? run_pong(sys, seconds, rt) : run_ping(sys, seconds, rate_hz, wait_ms, rt, stats_json);
  });
}
