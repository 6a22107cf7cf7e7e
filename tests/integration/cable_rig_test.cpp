// The cable-driven orthosis end to end over real DDS (issue 19): `talus-launch demo --rig cable`
// starts recorder, supervisor, bridge (sim-cable, the virtual human), controller (switched-cable)
// from the shipped files, arms, and runs ~10 strides. Its summary must speak the device's terms
// (ankle error in degrees during perturbation, tension error in newtons during tensioning, time
// per sub-law, slack) and show a trial without a trip: current within the device's limits
// (10 A commanded, 11 A measured), tension below 400 N, ankle in range. Bounds, not timing: the
// tick-rate part of the health verdict depends on the host's load and is reported, not asserted.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <regex>

#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "test_config.hpp"

using namespace talus;
using namespace talus::testing;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {



// The number after `prefix` on the summary line that starts with `line`.
double number_after(const std::string& out, const std::string& line, const std::string& prefix) {
  const std::regex re(line + "[^\n]*" + prefix + " ([-0-9.e+]+)");
  std::smatch m;
  if (!std::regex_search(out, m, re)) return NAN;
  return std::stod(m[1]);
}

}  // namespace

TEST(CableRig, TheShippedCableRigRunsOverDdsInTheDevicesTerms) {
  const std::string dir = "/tmp/talus-cable-rig-" + std::to_string(getpid());
  fs::remove_all(dir);
  // A cold winding model, a free dashboard port, and liveness limits above a loaded CI host's
  // hiccups (as tests/security/rogue_peer_test.cpp).
  ASSERT_NO_FATAL_FAILURE(make_test_config(dir, /*wide=*/true));

  auto env = test_env(unique_domain_id());
  env["TALUS_CONFIG_DIR"] = dir + "/config";
  ChildProcess launch({bin("talus-launch"), "demo", "--rig", "cable", "--duration", "12", "--trials-dir", dir + "/trials"},
                      env);
  const int rc = launch.wait(120s);
  const std::string out = launch.output();
  ASSERT_NE(rc, -1) << "talus-launch did not end\n" << out;
  std::cerr << out.substr(out.find("== talus-launch summary") == std::string::npos ? 0 : out.find("== talus-launch summary"))
            << "\n";
  EXPECT_NE(out.find("talus-launch: armed"), std::string::npos) << out;
  EXPECT_NE(out.find("  interruptions     0\n"), std::string::npos) << "no trip, no fault\n" << out;
  EXPECT_EQ(out.find("controller fault"), std::string::npos) << out;
  EXPECT_EQ(out.find("heel error"), std::string::npos) << "series-elastic terms on a cable device\n" << out;

  // Over DDS in real time the quality depends on the host (late answers add a tick of delay): the
  // bounds of issue 19 are asserted on the deterministic offline rig below; here only that the
  // figures are there, in their units, and sane.
  const double ankle_rms = number_after(out, "  left tracking     ankle error \\(perturbation\\)", "rms");
  const double ankle_max = number_after(out, "  left tracking     ankle error \\(perturbation\\)", "deg, max");
  EXPECT_GT(ankle_rms, 0.0) << out;
  EXPECT_LT(ankle_max, 25.0) << "deg: inside the software stop\n" << out;
  const double tension_rms = number_after(out, "  left tracking     tension error \\(tensioning\\)", "rms");
  EXPECT_GT(tension_rms, 0.0) << out;
  EXPECT_LT(tension_rms, 40.0) << "N against T_d = 40 N\n" << out;
  const double strides = number_after(out, "  left tracking     ankle error", "samples,");
  EXPECT_GE(strides, 6) << out;
  for (const char* sub : {"perturbation", "tensioning", "swing"}) {
    EXPECT_GT(number_after(out, "  left sub-laws    ", sub), 0.0) << sub << "\n" << out;
  }
  EXPECT_NE(out.find("; slack "), std::string::npos) << out;
  // Health: every problem listed may only be the host's tick rate.
  for (std::size_t pos = 0; (pos = out.find("  problem           ", pos)) != std::string::npos; ++pos) {
    EXPECT_EQ(out.compare(pos, 30, "  problem           tick rate "), 0) << out.substr(pos, 200);
  }
  if (rc != 0) std::cerr << "note: not healthy only on the tick rate (host load): reported, not asserted\n";
  fs::remove_all(dir);
}

// The same rig offline (talus-sim --rig: the bridge's backend + OutputGate and the controller's
// DeviceController from the same files, ticked together, deterministic): 30 strides of the
// virtual human on the shipped cable rig, the bounds of issue 19 item 3.
TEST(CableRig, ThirtyStridesOfflineOnTheShippedRig) {
  auto env = test_env(unique_domain_id());
  env["TALUS_RIG"] = "cable";
  ChildProcess sim({bin("talus-sim"), "--rig", "--duration", "33", "--json"}, env);
  ASSERT_EQ(sim.wait(120s), 0) << sim.output();
  const std::string out = sim.output();
  const auto j = nlohmann::json::parse(out.substr(out.find('{')));
  std::cerr << j.dump(2) << "\n";
  EXPECT_TRUE(j.at("ok").get<bool>()) << "no law fault";
  EXPECT_EQ(j.at("backend"), "sim-cable");
  EXPECT_EQ(j.at("law"), "switched-cable");
  EXPECT_GE(j.at("strides").get<int>(), 30);
  // Mid-late stance: the perturbation tracked (IFAC 2024 eq. 7-16; < 1.5 deg RMS over sigma_p).
  EXPECT_LT(j.at("ankle_error_perturbation_deg").at("rms").get<double>(), 1.5);
  // Early stance: never slack while the tensioning law runs, from the first stride on.
  EXPECT_EQ(j.at("slack_samples_tensioning").get<int>(), 0);
  EXPECT_LT(j.at("tension_error_tensioning_n").at("rms").get<double>(), 0.3 * 40.0)
      << "N over all of sigma_m, the 30 ms ramps from the heel-strike tension included";
  // Current within the device's limits: the law's 10 A saturation, the bridge's 10 A clamp.
  EXPECT_LE(j.at("max_applied_current_a").get<double>(), 10.0 + 1e-9);
  for (const char* sub : {"perturbation", "tensioning", "swing"}) EXPECT_GT(j.at("sublaw_s").at(sub).get<double>(), 1.0) << sub;
}
