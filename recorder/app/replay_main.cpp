// talus-replay: republishes a recording on DDS, exactly the recorded bytes, at the recorded
// pace (or faster, or as fast as possible), optionally only some topics.
//   talus-replay trial.mcap                       1x, every topic
//   talus-replay trial.mcap --speed 0             as fast as possible
//   talus-replay trial.mcap --topics talus/left/sensor_sample --loop
// CAUTION: replayed SafetyStatus/OperatorRequest/Heartbeat samples look live to every process
// on the domain; replay onto a domain with real hardware only with --topics chosen for it.
#include <algorithm>
#include <chrono>
#include <iostream>
#include <map>
#include <thread>

#include <spdlog/spdlog.h>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>

#include "talus/bus.hpp"
#include "talus/clock.hpp"
#include "talus/mcap/reader.hpp"
#include "talus/process.hpp"
#include "talus/record/raw_type.hpp"
#include "talus/topics.hpp"

using namespace talus;
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

namespace {

struct Out {
  fdds::DataWriter* writer = nullptr;
  uint64_t written = 0;
  uint64_t failed = 0;
};

QosClass qos_of(const std::string& topic, const mcap::Channel& ch) {
  for (const auto& t : topics::all({msg::DEVICE_LEFT, msg::DEVICE_RIGHT})) {
    if (t.name == topic) return t.qos;
  }
  const auto it = ch.metadata.find("talus_qos_class");
  if (it != ch.metadata.end()) {
    for (QosClass q : {QosClass::Sensor, QosClass::Command, QosClass::State, QosClass::Safety, QosClass::Event,
                       QosClass::Operator, QosClass::Heartbeat}) {
      if (it->second == qos_class_name(q)) return q;
    }
  }
  return QosClass::Event;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"talus-replay: republishes a recorded trial on DDS"};
  CommonOptions common;
  add_common_options(app, common);
  std::string file;
  std::vector<std::string> only, exclude;
  double speed = 1.0, wait_s = 2.0;
  bool loop = false, now_stamps = false;
  app.add_option("file", file, "the .mcap recording")->required();
  app.add_option("--speed", speed, "pace relative to the recording (1 = as recorded, 0 = as fast as possible)")
      ->check(CLI::Range(0.0, 1000.0));
  app.add_option("--topics", only, "replay only these topics");
  app.add_option("--exclude", exclude, "do not replay these topics");
  app.add_option("--wait-subscribers", wait_s, "wait up to this long for subscribers before starting [s]");
  app.add_flag("--loop", loop, "start again at the end");
  app.add_flag("--now-timestamps", now_stamps,
               "stamp samples with the current time instead of the recorded publish time");
  return run_cli("talus-replay", app, argc, argv, [&]() -> int {
    const SystemConfig sys = load_system(common, "talus-replay");
    mcap::McapReader reader(file);  // before any DDS activity: a bad file stops here
    std::set<std::string> topics;
    for (const auto& [id, ch] : reader.channels()) {
      if (!only.empty() && std::find(only.begin(), only.end(), ch.topic) == only.end()) continue;
      if (std::find(exclude.begin(), exclude.end(), ch.topic) != exclude.end()) continue;
      const auto sc = reader.schemas().find(ch.schema_id);
      if (sc == reader.schemas().end() || ch.message_encoding != "cdr") {
        spdlog::warn("{}: not CDR with a schema, skipped", ch.topic);
        continue;
      }
      topics.insert(ch.topic);
    }
    for (const auto& t : only) {
      if (!topics.count(t)) throw config::ConfigError("--topics " + t + ": no such channel in " + file);
    }
    if (topics.empty()) throw config::ConfigError(file + ": nothing to replay");

    bus::Participant participant(sys, "talus-replay");
    std::set<std::string> registered;
    std::map<uint16_t, Out> outs;
    for (const auto& [id, ch] : reader.channels()) {
      if (!topics.count(ch.topic)) continue;
      const std::string type = reader.schemas().at(ch.schema_id).name;
      if (!registered.count(type)) {
        uint32_t max = 64 * 1024;
        try {
          max = record::max_serialized_size(type);
        } catch (const std::exception&) {
        }
        participant.register_type_support(fdds::TypeSupport(new record::RawType(type, max)));
        registered.insert(type);
      }
      // The recording's QoS class as replayed: "<class>.replay" keeps every sample (a fast replay
      // must not overwrite reliable samples that are not yet acknowledged; config/fastdds_profiles.xml).
      const std::string profile = std::string(qos_class_name(qos_of(ch.topic, ch))) + ".replay";
      Out o;
      o.writer = participant.publisher()->create_datawriter_with_profile(participant.topic(ch.topic, type), profile);
      if (!o.writer) throw bus::DdsError("cannot create a writer for " + ch.topic + " with profile '" + profile + "'");
      outs[id] = o;
    }
    // Give late subscribers a chance to match (reliable volatile topics lose what is sent before).
    const int64_t wait_end = monotonic_ns() + static_cast<int64_t>(wait_s * 1e9);
    while (monotonic_ns() < wait_end && !shutdown_requested()) {
      bool all = true;
      for (auto& [id, o] : outs) {
        fdds::PublicationMatchedStatus st;
        o.writer->get_publication_matched_status(st);
        all = all && st.current_count > 0;
      }
      if (all) break;
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    spdlog::info("replaying {} topics of {} at {}", outs.size(), file,
                 speed > 0 ? std::to_string(speed) + "x" : "full speed");
    uint64_t total = 0;
    do {
      auto cursor = reader.messages(topics);
      mcap::MessageView m;
      int64_t wall0 = 0;
      uint64_t log0 = 0;
      record::RawSample sample;
      while (!shutdown_requested() && cursor.next(m)) {
        if (speed > 0) {
          if (!wall0) {
            wall0 = monotonic_ns();
            log0 = m.header.log_time;
          }
          const int64_t due = wall0 + static_cast<int64_t>(static_cast<double>(m.header.log_time - log0) / speed);
          const int64_t wait = due - monotonic_ns();
          if (wait > 0) sleep_or_shutdown(std::chrono::nanoseconds(wait));
        }
        auto& o = outs.at(m.channel->id);
        sample.bytes.assign(m.data, m.data + m.size);
        bool ok;
        if (now_stamps) {
          ok = o.writer->write(&sample);
        } else {
          const auto t = static_cast<int64_t>(m.header.publish_time);
          ok = o.writer->write_w_timestamp(&sample, fdds::HANDLE_NIL,
                                           eprosima::fastrtps::Time_t(static_cast<int32_t>(t / 1'000'000'000),
                                                                      static_cast<uint32_t>(t % 1'000'000'000))) ==
               ReturnCode_t::RETCODE_OK;
        }
        if (ok) {
          ++o.written;
          ++total;
        } else if (o.failed++ == 0) {
          spdlog::warn("{}: write failed", m.channel->topic);
        }
      }
    } while (loop && !shutdown_requested());
    // Let reliable samples reach their readers before the writers go away.
    for (auto& [id, o] : outs) o.writer->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(3, 0));
    uint64_t failed = 0;
    for (auto& [id, o] : outs) {
      failed += o.failed;
      participant.publisher()->delete_datawriter(o.writer);
    }
    spdlog::info("replayed {} samples ({} failed)", total, failed);
    return failed ? 1 : 0;
  });
}
