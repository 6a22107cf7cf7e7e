// talus-deploy --systemd: units per host from the shipped three-host manifest, checked for
// what they must say and, where systemd-analyze exists, verified by systemd itself.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>

#include "deploy_support.hpp"

using namespace talus::testing;
using namespace std::chrono_literals;
using ::testing::HasSubstr;
using ::testing::Not;
namespace fs = std::filesystem;

TEST(SystemdUnits, ThreeHostsEachGetTheirServicesInOrderWithTheirLimits) {
  const std::string dir = "/tmp/talus-systemd-test-" + std::to_string(getpid());
  fs::remove_all(dir);
  ChildProcess gen({bin("talus-deploy"), std::string(TALUS_SOURCE_DIR) + "/config/deploy/three-host.yaml", "--systemd",
                    dir, "--user", "talus"},
                   test_env(0));
  ASSERT_EQ(gen.wait(30s), 0) << gen.output();
  for (const std::string f :
       {"rig/talus-rig.target", "rig/talus-bridge-left.service", "control/talus-controller-left.service",
        "control/talus-discovery-1.service", "operator/talus-discovery-0.service", "operator/talus-supervisor.service",
        "operator/talus-recorder.service", "operator/talus-dashboard.service", "operator/talus-operator.target"}) {
    EXPECT_TRUE(fs::is_regular_file(dir + "/" + f)) << f;
  }
  EXPECT_FALSE(fs::exists(dir + "/rig/talus-supervisor.service"));
  const std::string bridge = read_text(dir + "/rig/talus-bridge-left.service");
  EXPECT_THAT(bridge, HasSubstr("ExecStart=" + std::string(TALUS_BIN_DIR) + "/talus-bridge --system \""));
  EXPECT_THAT(bridge,
              HasSubstr(" --device left --config \"" + std::string(TALUS_SOURCE_DIR) + "/config/bridge.yaml\""));
  EXPECT_THAT(bridge, HasSubstr("Restart=on-failure\nRestartSec=2000ms\n"));
  EXPECT_THAT(bridge, HasSubstr("Environment=\"ROS_DISCOVERY_SERVER=10.10.0.13:11811;10.10.0.12:11811\""));
  EXPECT_THAT(bridge, HasSubstr("LimitRTPRIO=99\nLimitMEMLOCK=infinity\nCPUAffinity=3\n"));
  EXPECT_THAT(bridge, HasSubstr("KillSignal=SIGTERM\n"));
  EXPECT_THAT(bridge, HasSubstr("User=talus\n"));
  const std::string sup = read_text(dir + "/operator/talus-supervisor.service");
  // The discovery server on this host first, then the processes in manifest order.
  EXPECT_THAT(sup, HasSubstr("After=network-online.target talus-discovery-0.service talus-recorder.service\n"));
  EXPECT_THAT(sup, Not(HasSubstr("LimitRTPRIO")));
  const std::string dash = read_text(dir + "/operator/talus-dashboard.service");
  EXPECT_THAT(dash, HasSubstr("Restart=always\n"));
  EXPECT_THAT(dash, HasSubstr("CPUQuota=50%\n"));
  const std::string rec = read_text(dir + "/operator/talus-recorder.service");
  EXPECT_THAT(rec, HasSubstr("\"--output-dir\" \"/var/lib/talus/trials/three-host\""));
  const std::string ds = read_text(dir + "/control/talus-discovery-1.service");
  EXPECT_THAT(ds, HasSubstr("ExecStart=/usr/bin/fast-discovery-server -i 1 -l 10.10.0.12 -p 11811\nRestart=always\n"));
  const std::string target = read_text(dir + "/operator/talus-operator.target");
  EXPECT_THAT(target, HasSubstr("Wants=network-online.target talus-discovery-0.service talus-recorder.service "
                                "talus-supervisor.service talus-dashboard.service\n"));
  EXPECT_THAT(target, HasSubstr("WantedBy=multi-user.target"));

  if (std::system("command -v systemd-analyze >/dev/null 2>&1") != 0) {
    std::printf("[ systemd ] systemd-analyze not installed: content checked only\n");
  } else {
    for (const std::string host : {"rig", "control", "operator"}) {
      std::string files;
      for (const auto& e : fs::directory_iterator(dir + "/" + host)) files += " " + e.path().string();
      // --man=no: no manual pages to look up; User= need not exist on this machine.
      const std::string cmd = "cd " + dir + "/" + host + " && systemd-analyze verify --man=no" + files + " 2>&1";
      std::FILE* p = popen(cmd.c_str(), "r");
      std::string out;
      char buf[512];
      while (p && std::fgets(buf, sizeof buf, p)) out += buf;
      const int rc = p ? pclose(p) : -1;
      std::printf("[ systemd ] systemd-analyze verify %s: exit %d%s%s\n", host.c_str(), WEXITSTATUS(rc),
                  out.empty() ? "" : ": ", out.c_str());
      EXPECT_EQ(WEXITSTATUS(rc), 0) << out;
      EXPECT_THAT(out, Not(HasSubstr("Unknown key"))) << out;
      EXPECT_THAT(out, Not(HasSubstr("Failed to parse"))) << out;
    }
  }
  fs::remove_all(dir);
}
