// One source for every current limit (issue 13 item 5), as the real processes start: a copy of
// config/ with one limit edited so that it contradicts another file, and talus-bridge,
// talus-controller and talus-supervisor each refuse to start (exit code 2, before any DDS
// activity) with a message naming both files, lines and keys.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "child_process.hpp"

using namespace talus;
using namespace talus::testing;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

class LimitRefusal : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = "/tmp/talus-limits-" + std::to_string(getpid()) + "-" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    fs::copy(std::string(TALUS_SOURCE_DIR) + "/config", dir_ + "/config", fs::copy_options::recursive);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Replaces `from` by `to` in config/<file>; returns the 1-based line it is on.
  int edit(const std::string& file, const std::string& from, const std::string& to) {
    const std::string path = dir_ + "/config/" + file;
    std::ifstream in(path);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    if (pos == std::string::npos) return 0;
    text.replace(pos, from.size(), to);
    std::ofstream(path) << text;
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
  }
  int line_of(const std::string& file, const std::string& what) {
    std::ifstream in(dir_ + "/config/" + file);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const auto pos = text.find(what);
    EXPECT_NE(pos, std::string::npos) << what;
    return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<long>(pos), '\n'));
  }

  // Runs `program` on the copy; returns exit code and output.
  std::pair<int, std::string> run(const std::string& program) {
    auto env = test_env(unique_domain_id());
    env["TALUS_CONFIG_DIR"] = dir_ + "/config";
    std::vector<std::string> argv{bin(program)};
    if (program != "talus-supervisor") argv.insert(argv.end(), {"--duration", "1"});  // it would start, and end
    ChildProcess p(argv, env);
    const int code = p.wait(20'000ms);
    return {code, p.output()};
  }

  std::string dir_;
};

}  // namespace

TEST_F(LimitRefusal, ControllerSaturationAboveTheSupervisorsLimitStopsEveryProcess) {
  const int line = edit("controller.yaml", "  current_limit_a: 5.0 ", "  current_limit_a: 6.0 ");
  const int sup = line_of("safety.yaml", "  commanded_current_max_a: 5.0");
  const std::string a =
      dir_ + "/config/controller.yaml:" + std::to_string(line) + ":20: actuator.current_limit_a = 6 A exceeds ";
  const std::string b =
      dir_ + "/config/safety.yaml:" + std::to_string(sup) + ":28: series_elastic.commanded_current_max_a = 5 A";
  for (const char* program : {"talus-bridge", "talus-controller", "talus-supervisor"}) {
    const auto [code, out] = run(program);
    EXPECT_EQ(code, 2) << program << "\n" << out;
    EXPECT_NE(out.find("configuration error: limits contradict each other across files (1 conflict)"),
              std::string::npos)
        << program << "\n"
        << out;
    EXPECT_NE(out.find(a + b), std::string::npos) << program << ": expected\n" << a + b << "\nin\n" << out;
  }
}

TEST_F(LimitRefusal, ASpringGuardPastThePotentiometersRangeStopsEveryProcess) {
  const int line = edit("controller.yaml", "  spring_guard_m: 0.020 ", "  spring_guard_m: 0.030 ");
  const std::string a = dir_ + "/config/controller.yaml:" + std::to_string(line) +
                        ":19: output.spring_guard_m = 0.03 m is not below " + dir_ + "/config/safety.yaml:";
  for (const char* program : {"talus-bridge", "talus-controller", "talus-supervisor"}) {
    const auto [code, out] = run(program);
    EXPECT_EQ(code, 2) << program << "\n" << out;
    EXPECT_NE(out.find(a), std::string::npos) << program << ": expected\n" << a << "\nin\n" << out;
    EXPECT_NE(out.find("series_elastic.spring_sensor_range_m = 0.025 m"), std::string::npos) << program << "\n" << out;
  }
}

TEST_F(LimitRefusal, DriveRatingBelowTheBridgeClampIsRefused) {
  const int line = edit("plant/sim-cable.yaml", "  peak_current_a: 15.0", "  peak_current_a: 8.0");
  const int clamp = line_of("bridge.yaml", "    hardware_current_limit_a: 10.0");
  const std::string expected =
      dir_ + "/config/bridge.yaml:" + std::to_string(clamp) +
      ":31: safety.cable.hardware_current_limit_a = 10 A exceeds " + dir_ +
      "/config/plant/sim-cable.yaml:" + std::to_string(line) +
      ":19: drive.peak_current_a = 8 A: the bridge's hardware clamp is above what the drive can deliver";
  // The shipped rig is series-elastic: the cable device's limits are checked once a cable device
  // is there, here the bridge told to simulate one.
  auto env = test_env(unique_domain_id());
  env["TALUS_CONFIG_DIR"] = dir_ + "/config";
  ChildProcess p({bin("talus-bridge"), "--backend", "sim-cable", "--duration", "1"}, env);
  EXPECT_EQ(p.wait(20'000ms), 2) << p.output();
  EXPECT_NE(p.output().find(expected), std::string::npos) << "expected\n" << expected << "\nin\n" << p.output();
}
