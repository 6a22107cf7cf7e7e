// The replay backend on MCAP recordings:
// a file written the way talus-record writes it is replayed field for field.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "replay_support.hpp"
#include "talus/config.hpp"
#include "talus/mcap/contracts.hpp"
#include "talus/mcap/sink.hpp"
#include "talus/mcap/writer.hpp"
#include "talus/topics.hpp"
#include "talus/wire.hpp"

using namespace talus;
using namespace talus::bridge;

namespace {

namespace contracts = talus::mcap::contracts;

// Samples of `left` on talus/left/sensor_sample, plus `right_count` decoys on the right topic.
void write_mcap(const std::string& path, const std::vector<msg::SensorSample>& left, std::size_t right_count,
                std::size_t chunk_size = 1 << 20) {
  mcap::WriterOptions wo;
  wo.chunk_size = chunk_size;
  mcap::McapWriter w(std::make_unique<mcap::FileSink>(path, true), wo);
  const auto* schema = contracts::find(talus::wire::type_name<msg::SensorSample>());
  ASSERT_NE(schema, nullptr);
  const uint16_t sid = w.add_schema(schema->type_name, contracts::kSchemaEncoding, schema->idl);
  const uint16_t lc = w.add_channel(sid, topics::sensor_sample(msg::DEVICE_LEFT).name, contracts::kMessageEncoding);
  const uint16_t rc = w.add_channel(sid, topics::sensor_sample(msg::DEVICE_RIGHT).name, contracts::kMessageEncoding);
  uint32_t seq = 0;
  for (std::size_t i = 0; i < left.size(); ++i) {
    const auto bytes = talus::wire::serialize(left[i]);
    const uint64_t t = 1'000'000'000ull + 1'000'000ull * i;
    w.write(lc, seq++, t, t, bytes.data(), bytes.size());
    if (i < right_count) {
      msg::SensorSample decoy = left[i];
      decoy.device_id(msg::DEVICE_RIGHT);
      decoy.heel_position_m(99.0);
      const auto d = talus::wire::serialize(decoy);
      w.write(rc, seq++, t, t, d.data(), d.size());
    }
  }
  w.close();
}

class ReplayMcap : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = "/tmp/talus-replay-mcap-" + std::to_string(getpid()) + "-" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  ReplayOptions options(const std::string& path) const {
    ReplayOptions o;
    o.file = path;
    o.topic = topics::sensor_sample(msg::DEVICE_LEFT).name;
    o.device_kind = msg::DEVICE_KIND_SERIES_ELASTIC;
    return o;
  }
  std::string dir_;
};

}  // namespace

TEST_F(ReplayMcap, ReplaysTheDevicesTopicFieldForField) {
  const auto trial = talus::testing::recorded_trial(300);
  const std::string path = dir_ + "/trial.mcap";
  write_mcap(path, trial, 100);
  ReplayBackend b(options(path));
  ASSERT_EQ(b.size(), trial.size()) << "the right device's messages must not be replayed";
  msg::SensorSample s;
  for (std::size_t i = 0; i < trial.size(); ++i) {
    ASSERT_TRUE(b.read(s));
    ASSERT_EQ(s, trial[i]) << "sample " << i;
  }
  EXPECT_FALSE(b.read(s));
  EXPECT_NE(b.error().find("end of recording"), std::string::npos);
}

TEST_F(ReplayMcap, TruncatedRecordingReplaysItsCompleteChunks) {
  const auto trial = talus::testing::recorded_trial(400);
  const std::string path = dir_ + "/killed.mcap";
  write_mcap(path, trial, 0, /*chunk_size=*/16 * 1024);
  std::filesystem::resize_file(path, std::filesystem::file_size(path) * 2 / 3);  // recorder killed
  ReplayBackend b(options(path));
  ASSERT_GT(b.size(), 0u);
  ASSERT_LT(b.size(), trial.size());
  msg::SensorSample s;
  for (std::size_t i = 0; i < b.size(); ++i) {
    ASSERT_TRUE(b.read(s));
    ASSERT_EQ(s, trial[i]) << i;
  }
}

TEST_F(ReplayMcap, MissingChannelOrDamagedFileIsNamed) {
  const auto trial = talus::testing::recorded_trial(10);
  const std::string path = dir_ + "/trial.mcap";
  write_mcap(path, trial, 0);
  auto o = options(path);
  o.topic = topics::sensor_sample(msg::DEVICE_RIGHT).name;  // the right channel exists but is empty
  try {
    ReplayBackend b(o);
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("holds no samples"), std::string::npos) << e.what();
  }
  std::ofstream(dir_ + "/garbage.mcap") << "not an mcap file at all";
  try {
    ReplayBackend b(options(dir_ + "/garbage.mcap"));
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("garbage.mcap"), std::string::npos) << e.what();
  }
}
