// bridge.yaml's udp section, as the real talus-bridge reads it: every bad value stops the
// process with exit code 2 and file:line:column, before any socket or DDS activity.
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "child_process.hpp"

using namespace talus;
using namespace talus::testing;
using namespace std::chrono_literals;

namespace {

class UdpConfig : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = "/tmp/talus-udp-config-" + std::to_string(getpid()) + "-" +
           ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::filesystem::remove_all(dir_);
    std::filesystem::copy(std::string(TALUS_SOURCE_DIR) + "/config", dir_, std::filesystem::copy_options::recursive);
    std::ifstream in(dir_ + "/bridge.yaml");
    shipped_.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  // Runs talus-bridge --backend udp on the shipped bridge.yaml with `from` replaced by `to`;
  // returns exit code and output.
  std::pair<int, std::string> run_with(const std::string& from, const std::string& to) {
    std::string text = shipped_;
    const auto pos = text.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    if (pos != std::string::npos) text.replace(pos, from.size(), to);
    std::ofstream(dir_ + "/bridge.yaml") << text;
    ChildProcess p({bin("talus-bridge"), "--config", dir_ + "/bridge.yaml", "--backend", "udp"},
                   test_env(unique_domain_id()));
    const int code = p.wait(20'000ms);
    return {code, p.output()};
  }
  // Line number (1-based) of `what` in the shipped file.
  int line_of(const std::string& what) const {
    const auto pos = shipped_.find(what);
    return 1 + static_cast<int>(std::count(shipped_.begin(), shipped_.begin() + static_cast<long>(pos), '\n'));
  }

  std::string dir_, shipped_;
};

}  // namespace

TEST_F(UdpConfig, BadValuesAreNamedWithFileAndLine) {
  struct Case {
    std::string from, to, expect;
  };
  const std::vector<Case> cases{
      {"device_address: 127.0.0.1", "device_address: 10.0.0.300",
       "udp.device_address: '10.0.0.300' is not an IPv4 address"},
      {"bind_address: 127.0.0.1", "bind_address: localhost", "udp.bind_address: 'localhost' is not an IPv4 address"},
      {"bind_port: 27001", "bind_port: 0", "udp.bind_port"},
      {"device_port: 27002", "device_port: 70000", "udp.device_port"},
      {"device_port: 27002", "device_port: 27001", "udp.device_port: equals bind_port on the same address"},
      {"device_timeout_ms: 20", "device_timeout_ms: 1.5", "udp.device_timeout_ms: must be at least two ticks"},
      {"device_timeout_ms: 20", "device_timeout_ms: 0", "udp.device_timeout_ms"},
      {"receive_buffer_kb: 1024", "receive_buffer_kb: 1", "udp.receive_buffer_kb"},
      {"receive_buffer_kb: 1024", "receive_bufer_kb: 1024", "udp.receive_bufer_kb"},  // typo: unknown key
  };
  for (const auto& c : cases) {
    const auto [code, out] = run_with(c.from, c.to);
    EXPECT_EQ(code, 2) << c.to << "\n" << out;
    EXPECT_NE(out.find("bridge.yaml:" + std::to_string(line_of(c.from)) + ":"), std::string::npos) << c.to << "\n"
                                                                                                   << out;
    EXPECT_NE(out.find(c.expect), std::string::npos) << c.to << "\n" << out;
  }
}

TEST_F(UdpConfig, MissingSectionIsNamed) {
  const auto start = shipped_.find("\nudp:");
  const auto end = shipped_.find("\nreplay:");
  ASSERT_NE(start, std::string::npos);
  const auto [code, out] = run_with(shipped_.substr(start, end - start), "");
  EXPECT_EQ(code, 2) << out;
  EXPECT_NE(out.find("missing required key 'udp' for backend udp"), std::string::npos) << out;
}
