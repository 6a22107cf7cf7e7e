// Two real processes exchange every contract over DDS; every field must arrive intact.
#include <gtest/gtest.h>

#include "child_process.hpp"

using namespace talus::testing;
using namespace std::chrono_literals;

TEST(ContractExchange, EveryContractArrivesIntactBetweenProcesses) {
  const auto env = test_env(unique_domain_id());
  ChildProcess verifier({bin("talus-contract-probe"), "verify", "--seconds", "40", "--min", "5"}, env);
  ChildProcess publisher({bin("talus-contract-probe"), "publish", "--seconds", "45"}, env);
  const int rc = verifier.wait(60s);
  publisher.stop();
  EXPECT_EQ(rc, 0) << "verifier output:\n" << verifier.output() << "\npublisher output:\n" << publisher.output();
  EXPECT_NE(verifier.output().find("ok   talus/right/sensor_sample"), std::string::npos) << verifier.output();
}

TEST(ContractExchange, BadConfigExitsWithPreciseErrorBeforeDds) {
  auto env = test_env(unique_domain_id());
  const std::string dir = "/tmp/talus-badcfg-" + std::to_string(getpid());
  std::system(
      ("mkdir -p " + dir + " && cp " + std::string(TALUS_SOURCE_DIR) + "/config/fastdds_profiles.xml " + dir +
       " && printf 'domain_id: 5\\ndds_profiles: fastdds_profiles.xml\\nparticipant_profile: talus_participant\\n"
       "devices:\\n  - name: left\\n    kind: sea\\n' > " +
       dir + "/talus.yaml")
          .c_str());
  env["TALUS_CONFIG_DIR"] = dir;
  ChildProcess p({bin("talus-contract-probe"), "publish", "--seconds", "5"}, env);
  EXPECT_EQ(p.wait(20s), 2);
  EXPECT_NE(p.output().find(dir + "/talus.yaml:6:11: devices[0].kind: 'sea' is not one of: series_elastic, cable"),
            std::string::npos)
      << p.output();
  std::system(("rm -rf " + dir).c_str());
}
