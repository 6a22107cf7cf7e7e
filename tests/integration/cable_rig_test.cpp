// The cable-driven orthosis end to end over real DDS (issue 19): `talus-launch demo --rig cable`
// starts recorder, supervisor, bridge (sim-cable, the virtual human), controller (switched-cable)
// from the shipped files, arms, and runs 30 strides. Its summary must speak the device's terms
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
#include <thread>

#include <nlohmann/json.hpp>

#include "child_process.hpp"
#include "session.hpp"
#include "talus/bus.hpp"
#include "talus/mcap/reader.hpp"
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
  ChildProcess launch(
      {bin("talus-launch"), "demo", "--rig", "cable", "--duration", "36", "--trials-dir", dir + "/trials"}, env);
  const int rc = launch.wait(180s);
  const std::string out = launch.output();
  ASSERT_NE(rc, -1) << "talus-launch did not end\n" << out;
  std::cerr << out.substr(
                   out.find("== talus-launch summary") == std::string::npos ? 0 : out.find("== talus-launch summary"))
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
  EXPECT_GE(strides, 30) << "30 strides without a trip\n" << out;
  // The per-stride figures are in the summary; their bounds are asserted in lockstep below (here
  // late answers on a loaded host move them).
  EXPECT_NE(out.find("  left per stride   tension within +-20 % of T_d in "), std::string::npos) << out;
  EXPECT_NE(out.find("; perturbation peak "), std::string::npos) << out;
  for (const char* sub : {"perturbation", "tensioning", "swing"}) {
    EXPECT_GT(number_after(out, "  left sub-laws    ", sub), 0.0) << sub << "\n" << out;
  }
  EXPECT_NE(out.find("; slack "), std::string::npos) << out;
  // Health: every problem listed may only be the host's tick rate.
  for (std::size_t pos = 0; (pos = out.find("  problem           ", pos)) != std::string::npos; ++pos) {
    EXPECT_EQ(out.compare(pos, 30, "  problem           tick rate "), 0) << out.substr(pos, 200);
  }
  if (rc != 0) std::cerr << "note: not healthy only on the tick rate (host load): reported, not asserted\n";

  // The recording's trial_end speaks the same terms (talus-record runs TrackingStats too).
  std::string file;
  for (const auto& e : fs::recursive_directory_iterator(dir + "/trials")) {
    if (e.path().extension() == ".mcap") file = e.path().string();
  }
  ASSERT_FALSE(file.empty()) << "no recording";
  mcap::McapReader reader(file);
  const std::vector<mcap::Metadata> metadata = reader.metadata();
  const mcap::Metadata* end = nullptr;
  for (const auto& m : metadata) {
    if (m.name == "trial_end") end = &m;
  }
  ASSERT_NE(end, nullptr);
  const std::string p = "talus/left/controller_state.";
  for (const char* k : {"ankle_error_perturbation_deg.rms", "tension_error_tensioning_n.rms", "sublaw_s.perturbation",
                        "sublaw_s.tensioning", "sublaw_s.swing", "slack_events", "slack_samples_tensioning",
                        "tension_band.max_relative_error", "perturbation_peak.min_ratio", "strides"}) {
    ASSERT_EQ(end->metadata.count(p + k), 1u) << k;
  }
  EXPECT_EQ(end->metadata.count(p + "heel_error_mm.rms"), 0u) << "series-elastic terms on a cable device";
  EXPECT_NEAR(std::stod(end->metadata.at(p + "ankle_error_perturbation_deg.rms")), ankle_rms, 0.2 * ankle_rms + 0.05)
      << "the recorder and the launcher score the same states";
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
  // Per stride: within +-20 % of T_d once the early-stance transient is over, every perturbation
  // made to more than 60 % of its prescribed peak.
  EXPECT_GT(j.at("tension_band").at("settled_samples").get<int>(), 1000);
  EXPECT_LE(j.at("tension_band").at("max_relative_error").get<double>(), 0.20);
  EXPECT_GE(j.at("perturbation_peak").at("strides").get<int>(), 30);
  EXPECT_GT(j.at("perturbation_peak").at("min_ratio").get<double>(), 0.60);
  // Current within the device's limits: the law's 10 A saturation, the bridge's 10 A clamp.
  EXPECT_LE(j.at("max_applied_current_a").get<double>(), 10.0 + 1e-9);
  for (const char* sub : {"perturbation", "tensioning", "swing"})
    EXPECT_GT(j.at("sublaw_s").at(sub).get<double>(), 1.0) << sub;
}

// Issue 19 item 3 over real DDS, deterministically: talus-bridge (sim-cable, the virtual human)
// and talus-controller (switched-cable) as separate processes in lockstep, the shipped cable rig
// otherwise, 33 s = 30 strides after the first. This test reads every ControllerState and
// SensorSample from the wire and scores them as talus-launch does (TrackingStats): no law fault,
// the per-stride bounds, current within the device's limits, swing safe. Lockstep removes the
// host's scheduling from the result (LockstepEquivalence shows it equals talus-sim --rig); the
// real-time run above reports the same figures for the live system.
TEST(CableRig, ThirtyStridesOverDdsInLockstepMeetTheBounds) {
  const std::string dir = "/tmp/talus-cable-lockstep-" + std::to_string(getpid());
  ASSERT_NO_FATAL_FAILURE(copy_config(dir));
  ASSERT_NO_FATAL_FAILURE(lockstep_without_supervisor(dir));

  constexpr uint64_t kTicks = 33'000;
  auto env = test_env(unique_domain_id());
  env["TALUS_RIG"] = "cable";
  for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
  const SystemConfig sys = load_system_config(dir + "/talus.yaml");
  ASSERT_EQ(sys.devices.size(), 1u);
  const msg::DeviceId dev = sys.devices.front().id;
  bus::Participant participant(sys, "cable-lockstep-test");
  auto states = participant.reader(topics::controller_state(dev), bus::ReaderRole::Record);
  auto samples = participant.reader(topics::sensor_sample(dev), bus::ReaderRole::Record);

  ChildProcess bridge({bin("talus-bridge"), "--config-dir", dir, "--ticks", std::to_string(kTicks)}, env);
  const auto match_deadline = std::chrono::steady_clock::now() + 30s;
  while (samples->status().matched == 0 && std::chrono::steady_clock::now() < match_deadline)
    std::this_thread::sleep_for(10ms);
  ASSERT_GT(samples->status().matched, 0) << bridge.output();
  ChildProcess controller({bin("talus-controller"), "--config-dir", dir}, env);

  launch::TrackingStats tracking(0.001);
  uint64_t n_states = 0, n_samples = 0;
  double max_current_a = 0.0, max_tension_n = 0.0, max_abs_ankle_rad = 0.0;
  double swing_max_tension_n = 0.0, swing_max_current_a = 0.0;  // the law's own view in swing
  bool fault = false;
  std::string fault_reason;
  msg::ControllerState st;
  msg::SensorSample sm;
  const auto deadline = std::chrono::steady_clock::now() + 240s;
  auto drain = [&] {
    while (states->take(st)) {
      ++n_states;
      tracking.on_state(st, true);
      // Swing after the law's warm-up (two strides to learn the period and toe landmark, 2.5 s
      // as tests/cable): before it the switching may enter swing with the stance tension on.
      if (st.active_sublaw() == msg::SUBLAW_SWING && st.sample_sequence_number() > 2500) {
        swing_max_tension_n = std::max(swing_max_tension_n, st.measured());
        swing_max_current_a = std::max(swing_max_current_a, std::abs(st.current_command_a()));
      }
      if (st.mode() == msg::MODE_FAULT && !fault) {
        fault = true;
        fault_reason = st.fault_reason().to_string();
      }
    }
    while (samples->take(sm)) {
      ++n_samples;
      max_current_a = std::max(max_current_a, std::abs(sm.applied_current_a()));
      max_tension_n = std::max(max_tension_n, sm.truth().cable_tension_n());
      max_abs_ankle_rad = std::max(max_abs_ankle_rad, std::abs(sm.truth().ankle_angle_rad()));
    }
  };
  while (std::chrono::steady_clock::now() < deadline && bridge.running()) {
    if (states->wait(50ms)) drain();
  }
  drain();
  ASSERT_EQ(bridge.wait(10s), 0) << bridge.output();
  EXPECT_EQ(controller.stop(), 0) << controller.output();
  drain();

  const auto& ankle = tracking.quantities()[msg::TRACKED_ANKLE_ANGLE_RAD];
  const auto& band = tracking.tension_band();
  const auto& peaks = tracking.perturbation_peaks();
  std::printf(
      "[ measured ] over DDS in lockstep: %llu states, %llu samples, %u strides; ankle (perturbation) rms %.3f deg, "
      "max %.2f deg; %s; slack %llu samples while tensioning; max current %.2f A, tension %.1f N; swing "
      "tension %.1f N, current %.2f A; |ankle| %.1f deg\n",
      static_cast<unsigned long long>(n_states), static_cast<unsigned long long>(n_samples), tracking.strides(),
      ankle.rms(), ankle.max_abs * ankle.scale, tracking.stride_text().c_str(),
      static_cast<unsigned long long>(tracking.slack_samples_tensioning()), max_current_a, max_tension_n,
      swing_max_tension_n, swing_max_current_a, max_abs_ankle_rad * 57.29577951308232);
  // Every answer of the lockstep reached this reader (reliable, deep history).
  EXPECT_GE(n_states, kTicks - 10);
  EXPECT_FALSE(fault) << fault_reason;
  EXPECT_GE(tracking.strides(), 30u);
  EXPECT_LT(ankle.rms(), 1.5) << "deg RMS over sigma_p";
  EXPECT_GE(peaks.windows, 29u);
  EXPECT_GT(peaks.min_ratio, 0.60) << "every perturbation made to more than 60 % of its prescribed peak";
  EXPECT_GT(band.samples, 1000u);
  EXPECT_LE(band.max_relative_error, 0.20) << "tension within +-20 % of T_d after the early-stance transient";
  EXPECT_EQ(tracking.slack_samples_tensioning(), 0u) << "never slack while tensioning";
  EXPECT_LE(max_current_a, 10.0 + 1e-9) << "A: the cable device's 10 A clamp (config/bridge.yaml safety.cable)";
  EXPECT_LT(max_tension_n, 400.0) << "N: below safety.yaml's cable tension limit";
  EXPECT_LT(max_abs_ankle_rad, 0.4363) << "inside the law's software stop";
  EXPECT_LT(swing_max_tension_n, 30.0) << "N: swing holds a low pretension, the foot is free (as tests/cable)";
  EXPECT_LE(swing_max_current_a, 5.0 + 1e-9) << "A: switched-cable.yaml swing.current_limit_a";
  unsetenv("TALUS_RIG");
  fs::remove_all(dir);
}
