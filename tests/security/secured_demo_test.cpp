// The secured demo on the shipped rig (one device): a PKI made by talus-security init from
// config/talus.yaml, then config/launch/demo-secured.yaml with every process secured,
// including the recorder and the dashboard, whose readers cover every topic of both sides
// (a device that appears later is recorded): their permissions must allow all of them, or the
// recorder cannot start. The trial is recorded and the dashboard's heartbeat reaches the launcher.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "child_process.hpp"
#include "talus/mcap/reader.hpp"
#include "talus/topics.hpp"
#include "test_config.hpp"

using namespace talus;
using namespace talus::testing;
namespace fs = std::filesystem;

TEST(SecuredDemo, RecorderAndDashboardRunSecuredOnTheShippedRig) {
  const std::string dir = "/tmp/talus-secured-demo-" + std::to_string(getpid());
  fs::remove_all(dir);
  // A cold winding (no 9 s cool-down before arming), a free dashboard port (tests beside this
  // one run dashboards too), no shipped security folder.
  ASSERT_NO_FATAL_FAILURE(make_test_config(dir, /*wide=*/false));
  fs::remove_all(dir + "/config/security");
  auto env = test_env(unique_domain_id());
  env["TALUS_CONFIG_DIR"] = dir + "/config";
  env["TALUS_SECURITY_DIR"] = dir + "/config/security";
  {
    ChildProcess init({bin("talus-security"), "init", dir + "/config/security"}, env);
    ASSERT_EQ(init.wait(std::chrono::seconds(120)), 0) << init.output();
  }
  ChildProcess launch({bin("talus-launch"), "demo-secured", "--duration", "6", "--trials-dir", dir + "/trials"}, env);
  launch.wait(std::chrono::seconds(120));
  const std::string out = launch.output();
  EXPECT_EQ(out.find("exited with code"), std::string::npos) << out;
  EXPECT_NE(out.find("runs as identity 'operator'"), std::string::npos) << out;
  if (fs::exists(bin("talus-dashboard"))) {
    EXPECT_NE(out.find("dashboard         http"), std::string::npos) << "the secured dashboard's heartbeat\n" << out;
  }
  std::string file;
  if (fs::exists(dir + "/trials")) {
    for (const auto& e : fs::recursive_directory_iterator(dir + "/trials")) {
      if (e.path().extension() == ".mcap") file = e.path().string();
      if (e.path().filename() == "recorder.log") {
        std::ifstream log(e.path());
        std::string text((std::istreambuf_iterator<char>(log)), std::istreambuf_iterator<char>());
        EXPECT_NE(text.find("runs as identity 'recorder'"), std::string::npos) << text.substr(0, 4000);
      }
    }
  }
  ASSERT_FALSE(file.empty()) << "no recording\n" << out;
  mcap::McapReader r(file);
  bool samples = false;
  for (const auto& m : r.metadata()) {
    if (m.name != "trial_end") continue;
    const std::string key = topics::sensor_sample(msg::DEVICE_LEFT).name + ".ticks";
    const auto it = m.metadata.find(key);
    ASSERT_NE(it, m.metadata.end()) << "trial_end has no " << key << " (no sample recorded?)\n" << out;
    samples = std::stoull(it->second) > 1000;
  }
  EXPECT_TRUE(samples) << "the secured recorder recorded the 1 kHz samples";
  fs::remove_all(dir);
}
