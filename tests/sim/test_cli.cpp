// The talus-sim executable: flags, --json, --out.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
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
