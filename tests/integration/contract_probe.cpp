// talus-contract-probe: two real processes exchange every Talus contract over DDS.
//   talus-contract-probe publish [--seconds S]   publishes samples of every contract
//   talus-contract-probe verify  [--min N]       rebuilds each expected sample from its index
//                                                and compares every field; exit 0 when every
//                                                contract arrived N times intact
// Also useful across lab machines: run one role on each host to check DDS connectivity.
#include <iostream>
#include <map>
#include <memory>

#include <spdlog/spdlog.h>

#include "contract_samples.hpp"
#include "talus/bus.hpp"
#include "talus/clock.hpp"
#include "talus/process.hpp"

using namespace talus;

namespace {

struct Channel {
  virtual ~Channel() = default;
  virtual void publish(uint64_t n) = 0;
  virtual void poll() = 0;
  std::string name;
  uint64_t received = 0;
  uint64_t mismatched = 0;
};

template <typename T>
struct TypedChannel : Channel {
  std::unique_ptr<talus::bus::Writer<T>> writer;
  std::unique_ptr<talus::bus::Reader<T>> reader;
  T sample;
  void publish(uint64_t n) override {
    testing::fill(sample, n);
    writer->write(sample);
  }
  void poll() override {
    while (reader->take(sample)) {
      T expected;
      testing::fill(expected, testing::index_of(sample));
      ++received;
      if (!(expected == sample)) {
        ++mismatched;
        spdlog::error("{}: sample {} differs from what was sent", name, testing::index_of(sample));
      }
    }
  }
};

template <typename T>
std::unique_ptr<Channel> channel(talus::bus::Participant& p, const Topic<T>& topic, bool publisher) {
  auto c = std::make_unique<TypedChannel<T>>();
  c->name = topic.name;
  if (publisher) c->writer = p.writer(topic);
  else c->reader = p.reader(topic);
  return c;
}

std::vector<std::unique_ptr<Channel>> all_channels(talus::bus::Participant& p, bool pub) {
  std::vector<std::unique_ptr<Channel>> v;
  for (auto d : {msg::DEVICE_LEFT, msg::DEVICE_RIGHT}) {
    v.push_back(channel(p, topics::sensor_sample(d), pub));
    v.push_back(channel(p, topics::actuator_command(d), pub));
    v.push_back(channel(p, topics::controller_state(d), pub));
  }
  v.push_back(channel(p, topics::safety_status(), pub));
  v.push_back(channel(p, topics::safety_event(), pub));
  v.push_back(channel(p, topics::operator_request(), pub));
  v.push_back(channel(p, topics::operator_response(), pub));
  v.push_back(channel(p, topics::heartbeat(), pub));
  return v;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Exchange every Talus contract over DDS and check each field arrives intact"};
  CommonOptions common;
  add_common_options(app, common);
  std::string role;
  double seconds = 20.0;
  uint64_t min_samples = 5;
  app.add_option("role", role, "publish | verify")->required()->check(CLI::IsMember({"publish", "verify"}));
  app.add_option("--seconds", seconds, "how long to publish, or to wait for samples");
  app.add_option("--min", min_samples, "samples of each contract the verifier needs");
  return run_cli("talus-contract-probe", app, argc, argv, [&]() -> int {
    const SystemConfig sys = load_system(common, "talus-contract-probe");
    talus::bus::Participant participant(sys, "talus-contract-probe-" + role);
    const bool pub = role == "publish";
    auto channels = all_channels(participant, pub);
    const int64_t end = monotonic_ns() + static_cast<int64_t>(seconds * 1e9);
    uint64_t n = 1;
    while (!shutdown_requested() && monotonic_ns() < end) {
      if (pub) {
        for (auto& c : channels) c->publish(n);
        ++n;
      } else {
        bool done = true;
        for (auto& c : channels) {
          c->poll();
          done = done && c->received >= min_samples;
        }
        if (done) break;
      }
      sleep_or_shutdown(std::chrono::milliseconds(5));
    }
    // The work is done: a hanging DDS teardown (Fast DDS 2.9, seen in a fresh-clone run: the
    // publisher stuck for 57 s after its last round) must not keep the probe.
    if (pub) {
      spdlog::info("published {} rounds of every contract", n - 1);
      exit_if_teardown_hangs("talus-contract-probe", 0, std::chrono::seconds(10));
      return 0;
    }
    bool ok = true;
    for (auto& c : channels) {
      const bool good = c->received >= min_samples && c->mismatched == 0;
      ok = ok && good;
      std::cout << (good ? "ok   " : "FAIL ") << c->name << ": " << c->received << " received, " << c->mismatched
                << " differing\n";
    }
    exit_if_teardown_hangs("talus-contract-probe", ok ? 0 : 1, std::chrono::seconds(10));
    return ok ? 0 : 1;
  });
}
