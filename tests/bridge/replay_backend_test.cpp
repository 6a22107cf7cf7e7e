// The replay backend: CSV recordings read back exactly, in order, once or looping, and every
// problem in a recording named by file and line.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <sstream>

#include "replay_support.hpp"
#include "talus/config.hpp"

using namespace talus;
using namespace talus::bridge;
using talus::testing::recorded_trial;
using talus::testing::same_recorded_fields;
using talus::testing::write_csv;

namespace {

class ReplayTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = "/tmp/talus-replay-test-" + std::to_string(getpid()) + "-" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string file(const std::string& name, const std::string& text) const {
    const std::string p = dir_ + "/" + name;
    std::ofstream(p) << text;
    return p;
  }
  ReplayOptions options(const std::string& path, bool loop = false) const {
    ReplayOptions o;
    o.file = path;
    o.loop = loop;
    o.period_ns = 1'000'000;
    o.device_kind = msg::DEVICE_KIND_SERIES_ELASTIC;
    return o;
  }
  // The ConfigError message of loading `text` as a recording.
  std::string load_error(const std::string& text) const {
    try {
      ReplayBackend b(options(file("bad.csv", text)));
    } catch (const config::ConfigError& e) {
      return e.what();
    }
    return "(loaded without error)";
  }

  std::string dir_;
};

}  // namespace

TEST_F(ReplayTest, CsvRoundTripKeepsEveryFieldExactly) {
  const auto trial = recorded_trial(300);
  const std::string path = dir_ + "/trial.csv";
  talus::testing::write_csv(path, trial);
  const auto back = replay::read_samples(*replay::open(path, ""));
  ASSERT_EQ(back.size(), trial.size());
  for (std::size_t i = 0; i < trial.size(); ++i) ASSERT_EQ(back[i], trial[i]) << "sample " << i;
}

// The columns are the IDL's member paths, all of them: read idl/SensorSample.idl and compare.
TEST_F(ReplayTest, ColumnsAreExactlyTheIdlMemberPaths) {
  std::ifstream in(std::string(TALUS_SOURCE_DIR) + "/idl/SensorSample.idl");
  std::map<std::string, std::vector<std::pair<std::string, std::string>>> structs;  // name -> (type, member)
  std::string line, current;
  while (std::getline(in, line)) {
    line = line.substr(0, line.find("//"));
    std::istringstream words(line);
    std::string a, b;
    words >> a >> b;
    if (a == "struct") {
      current = b;
    } else if (a == "};") {
      current.clear();
    } else if (!current.empty() && !b.empty() && b.back() == ';') {
      structs[current].emplace_back(a, b.substr(0, b.size() - 1));
    }
  }
  ASSERT_TRUE(structs.count("SensorSample"));
  std::vector<std::string> paths;
  std::function<void(const std::string&, const std::string&)> walk = [&](const std::string& type,
                                                                         const std::string& prefix) {
    for (const auto& [t, m] : structs[type]) {
      if (structs.count(t)) walk(t, prefix + m + ".");
      else paths.push_back(prefix + m);
    }
  };
  walk("SensorSample", "");
  EXPECT_EQ(trialfile::table_columns(msg::SensorSample::kTypeName), paths);
}

TEST_F(ReplayTest, ReplaysInOrderThenEnds) {
  const auto trial = recorded_trial(200);
  const std::string path = dir_ + "/trial.csv";
  talus::testing::write_csv(path, trial);
  ReplayBackend b(options(path));
  EXPECT_EQ(b.pacing(), Pacing::Bridge);
  EXPECT_EQ(b.size(), 200u);
  msg::SensorSample s;
  for (std::size_t i = 0; i < trial.size(); ++i) {
    ASSERT_TRUE(b.read(s)) << b.error();
    ASSERT_TRUE(same_recorded_fields(trial[i], s)) << "sample " << i;
    b.write(ActuatorFrame{i % 2 ? 0.25 * static_cast<double>(i % 8) : 0.0, i % 2 == 1});
  }
  EXPECT_FALSE(b.read(s));
  EXPECT_NE(b.error().find("end of recording"), std::string::npos) << b.error();
  EXPECT_FALSE(b.read(s)) << "stays ended";
  EXPECT_EQ(b.samples_replayed(), 200u);
  EXPECT_EQ(b.commands(), 200u);
  EXPECT_EQ(b.commands_enabled(), 100u);
  EXPECT_EQ(b.max_abs_command_a(), 1.75);
}

TEST_F(ReplayTest, LoopingKeepsHardwareTimeIncreasing) {
  const auto trial = recorded_trial(50);
  const std::string path = dir_ + "/trial.csv";
  talus::testing::write_csv(path, trial);
  ReplayBackend b(options(path, /*loop=*/true));
  const int64_t pass_ns = trial.back().hw_time_ns() - trial.front().hw_time_ns() + 1'000'000;
  msg::SensorSample s;
  int64_t prev = -1;
  for (std::size_t k = 0; k < 130; ++k) {
    ASSERT_TRUE(b.read(s)) << b.error();
    const std::size_t pass = k / trial.size();
    ASSERT_TRUE(same_recorded_fields(trial[k % trial.size()], s, static_cast<int64_t>(pass) * pass_ns)) << k;
    ASSERT_EQ(s.hw_time_ns() - prev, prev < 0 ? s.hw_time_ns() + 1 : 1'000'000)
        << "one period per tick, also at the seam";
    prev = s.hw_time_ns();
  }
  EXPECT_EQ(b.passes(), 3u);
}

TEST_F(ReplayTest, ReadsTheTalusExportLayout) {
  // What talus-export writes: mcap.* columns first, enum names, 1/0 booleans, any column order.
  const auto path = file("export.csv",
                         "mcap.log_time_ns,mcap.publish_time_ns,mcap.sequence,device_id,device_kind,hw_time_ns,"
                         "heel_position_m,raw.spring_pot_adc,valid.spring,output_gate,truth.present\n"
                         "1700000000000000000,1700000000000000000,0,DEVICE_LEFT,DEVICE_KIND_SERIES_ELASTIC,0,"
                         "0.0125,2048,1,GATE_OPEN,0\n"
                         "1700000000001000000,1700000000001000000,1,DEVICE_LEFT,DEVICE_KIND_SERIES_ELASTIC,1000000,"
                         "-3.5e-05,2047,0,GATE_HARDWARE_ESTOP,0\n");
  ReplayBackend b(options(path));
  msg::SensorSample s;
  ASSERT_TRUE(b.read(s));
  EXPECT_EQ(s.heel_position_m(), 0.0125);
  EXPECT_EQ(s.raw().spring_pot_adc(), 2048);
  EXPECT_TRUE(s.valid().spring());
  EXPECT_FALSE(s.valid().transmission()) << "a field the file does not have is not valid";
  ASSERT_TRUE(b.read(s));
  EXPECT_EQ(s.hw_time_ns(), 1'000'000);
  EXPECT_EQ(s.heel_position_m(), -3.5e-05);
  EXPECT_FALSE(s.valid().spring());
  EXPECT_EQ(s.output_gate(), msg::GATE_HARDWARE_ESTOP);
  EXPECT_FALSE(b.read(s));
}

TEST_F(ReplayTest, ProblemsInARecordingNameFileAndLine) {
  const std::string head = "hw_time_ns,device_kind,heel_position_m,raw.motor_current_adc\n";
  EXPECT_NE(
      load_error("hw_time_ns,heel_pos_m\n0,1\n").find("bad.csv:1: column 2 'heel_pos_m' is not a SensorSample field"),
      std::string::npos);
  EXPECT_NE(load_error("hw_time_ns,hw_time_ns\n").find("bad.csv:1: column 'hw_time_ns' appears twice"),
            std::string::npos);
  EXPECT_NE(load_error("heel_position_m\n0.1\n").find("bad.csv:1: header has no hw_time_ns column"), std::string::npos);
  EXPECT_NE(load_error("# only a comment\n\n").find("no header row"), std::string::npos);
  EXPECT_NE(load_error(head).find("holds no samples"), std::string::npos);
  EXPECT_NE(load_error(head + "0,0,0.1,5\n1000000,0,0.1\n").find("bad.csv:3: 3 values, but the header has 4 columns"),
            std::string::npos);
  EXPECT_NE(
      load_error(head + "# comment\n0,0,abc,5\n").find("bad.csv:3: column 3 (heel_position_m): 'abc' is not a number"),
      std::string::npos);
  EXPECT_NE(load_error(head + "0,0,0.1,40000\n").find("bad.csv:2: column 4 (raw.motor_current_adc): '40000' is not a"),
            std::string::npos)
      << "int16 overflow";
  EXPECT_NE(load_error(head + "0,7,0.1,5\n").find("'7' is out of range for this enum (0..1)"), std::string::npos);
  EXPECT_NE(load_error(head + "0,CABLE,0.1,5\n").find("'CABLE' is neither an enumerator name"), std::string::npos);
  EXPECT_NE(load_error("hw_time_ns,valid.spring\n0,yes\n").find("'yes' is not a boolean"), std::string::npos);
  EXPECT_NE(load_error(head + "0,DEVICE_KIND_CABLE,0.1,5\n")
                .find("sample 1 is from a cable device, but this device is series_elastic in talus.yaml"),
            std::string::npos);
  EXPECT_NE(load_error(head + "0,0,0.1,5\n2000000,0,0.1,5\n4000000,0,0.1,5\n")
                .find("recorded at 500.0 Hz (median hw_time_ns step 2000000 ns), but the bridge ticks at 1000.0 Hz"),
            std::string::npos);
  try {
    ReplayBackend b(options(dir_ + "/missing.csv"));
    FAIL();
  } catch (const config::ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("missing.csv: cannot open recording"), std::string::npos) << e.what();
  }
}
