// The talus-sim executable: flags, --json, --out.
#include <gtest/gtest.h>
#include <unistd.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "sim_cli.hpp"
#include "talus/simrun/run.hpp"

namespace {
talus::testing::SimRun sh(const std::string& args) { return talus::testing::run_talus_sim(args); }
}  // namespace

TEST(SimCli, TableJsonHasThePromisedShape) {
  const auto r = sh("--table 6.1 --json --cases 1,3 --quiet");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_EQ(j["cases"].size(), 2u);
  const auto& c = j["cases"][0];
  EXPECT_EQ(c["case"], 1);
  EXPECT_EQ(c["weight_kg"], 80);
  EXPECT_EQ(c["stride_s"], 1.0);
  EXPECT_EQ(c["q"], 1);
  EXPECT_NEAR(c["pid"]["norm2"].get<double>(), 1.23, 0.02);
  EXPECT_NEAR(c["pid"]["norminf_m"].get<double>(), 0.018, 0.001);
  EXPECT_EQ(c["thesis"]["adaptive"]["norminf_m"], 0.007);
  EXPECT_EQ(c["thesis"]["pid"]["norm2"], 1.23);
  EXPECT_NEAR(c["adaptive"]["norminf_m"].get<double>(), 0.007, 0.00105);
  EXPECT_GT(c["ratio_pid_over_adaptive"]["norminf"].get<double>(), 1.8);
  EXPECT_EQ(j["cases"][1]["stride_s"], 0.7);
}

TEST(SimCli, SingleRunWritesCsvAndJson) {
  const std::string csv = ::testing::TempDir() + "talus_cli_trace.csv";
  const auto r =
      sh("--plant euler --law pid --weight 60 --stride 0.8 --duration 0.02 --dt 1e-4 --json --quiet --out " + csv);
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["ticks"], 200);
  EXPECT_TRUE(j["ok"].get<bool>());
  std::ifstream f(csv);
  std::string line;
  int rows = -1;
  while (std::getline(f, line)) ++rows;
  EXPECT_EQ(rows, 200);
  std::remove(csv.c_str());
}

TEST(SimCli, YamlConfigAndOverrides) {
  const auto r = sh(std::string("--config ") + TALUS_SOURCE_DIR +
                    "/config/sim/thesis-case3-pid.yaml --plant euler --cycles 1 --json --quiet");
  ASSERT_EQ(r.status, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["cycles"], 1);
  EXPECT_NEAR(j["duration_s"].get<double>(), 0.7, 1e-9);
}

TEST(SimCli, RejectsBadInput) {
  EXPECT_NE(sh("--law lqr").status, 0);
  EXPECT_NE(sh("--table 9.9").status, 0);
}

// Issue 12: with no other flag the adaptive law starts from the measured state (start-up blend,
// as talus-controller) and does not fault at t = 0, on every plant; --adaptive-blend 0 is the
// thesis start, and a file or flag still sets the fault limit.
TEST(SimCli, AdaptiveWithDefaultFlagsStartsWithoutAFaultOnEveryPlant) {
  for (const char* plant : {"thesis", "euler", "realistic"}) {
    const auto r = sh(std::string("--law adaptive --plant ") + plant + " --duration 0.3 --json --quiet");
    ASSERT_EQ(r.status, 0) << plant << ": " << r.out;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_TRUE(j["ok"].get<bool>()) << plant << ": " << j.value("failure", std::string());
    EXPECT_GT(j["ticks"].get<int>(), 29000) << plant;
  }
  const auto thesis_start =
      nlohmann::json::parse(sh("--law adaptive --adaptive-blend 0 --duration 0.01 --json --quiet").out);
  EXPECT_FALSE(thesis_start["ok"].get<bool>());  // App. C's start on App. C's gains: the known t = 0 fault
  const auto limited = nlohmann::json::parse(
      sh("--law adaptive --plant realistic --adaptive-force-fault 2e4 --duration 0.01 --json --quiet").out);
  EXPECT_FALSE(limited["ok"].get<bool>());
}

// --rig --arm-at / --disarm-at: the supervisor's verdict over simulated time, and its own checks
// (safety.yaml through its Monitor) on every tick.
TEST(SimCli, RigArmsOnScheduleAndReportsWhatTheSupervisorWouldTripOn) {
  const std::string cfg = std::string(TALUS_SOURCE_DIR) + "/config";
  auto r = sh("--rig --config-dir " + cfg + " --duration 8 --arm-at 3,6 --disarm-at 4.5 --json --quiet");
  ASSERT_EQ(r.status, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["armings"], 2);
  EXPECT_EQ(j["trips"]["ticks"], 0) << r.out;
  EXPECT_FALSE(j["trips"].contains("first"));
  // The gate is open exactly while armed: ticks at 3.000-4.499 s and 6.000-8.000 s (the run's last).
  const auto open = j["gate_open_ticks"].get<int>();
  EXPECT_EQ(open, 1500 + 2001);
  EXPECT_EQ(j["heel_error_mm"]["samples"], open) << "tracking is counted while armed";
  EXPECT_LT(j["ankle_deg_while_armed"]["max"].get<double>(), 15.0);
  EXPECT_GT(j["ankle_deg_while_armed"]["min"].get<double>(), -25.0);

  // A limit the walking subject passes: the first trip is named as the supervisor would.
  const std::string dir = "/tmp/talus-sim-rig-limits-" + std::to_string(getpid());
  std::filesystem::remove_all(dir);
  std::filesystem::copy(cfg, dir, std::filesystem::copy_options::recursive);
  {
    std::ifstream in(dir + "/safety.yaml");
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    const std::string from = "  ankle_angle_max_deg: 15.0";
    const auto pos = text.find(from);
    ASSERT_NE(pos, std::string::npos);
    text.replace(pos, from.size(), "  ankle_angle_max_deg: 10.0");
    std::ofstream(dir + "/safety.yaml") << text;
  }
  r = sh("--rig --config-dir " + dir + " --duration 8 --arm-at 3 --json --quiet");
  std::filesystem::remove_all(dir);
  ASSERT_EQ(r.status, 0) << r.out;
  j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j["trips"].contains("first")) << r.out;
  EXPECT_EQ(j["trips"]["first"]["reason"], "ANKLE_ANGLE");
  EXPECT_NEAR(j["trips"]["first"]["limit"].get<double>(), 10.0 * M_PI / 180.0, 1e-9);
  EXPECT_GT(j["trips"]["ticks"].get<int>(), 0);

  r = sh("--rig --config-dir " + cfg + " --duration 1 --arm-at -1 --quiet");
  EXPECT_NE(r.status, 0) << "a negative arming time is refused";
}
