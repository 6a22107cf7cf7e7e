// Where operator requests may come from (talus/origin.hpp): the rules as written in
// safety.yaml, their errors, and the decision on the addresses a peer announces.
#include <gtest/gtest.h>

#include <stdexcept>

#include "talus/origin.hpp"

using namespace talus;

namespace {
constexpr uint32_t ip(uint32_t a, uint32_t b, uint32_t c, uint32_t d) { return a << 24 | b << 16 | c << 8 | d; }
std::string error_of(const std::string& rule) {
  try {
    parse_origin_policy({rule});
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(OriginPolicy, ParsesThisHostNetworksAndSingleAddresses) {
  const OriginPolicy p = parse_origin_policy({"this-host", "10.20.0.0/16", "192.168.1.7", "0.0.0.0/0"});
  EXPECT_TRUE(p.this_host);
  ASSERT_EQ(p.networks.size(), 3u);
  EXPECT_EQ(p.networks[0].address, ip(10, 20, 0, 0));
  EXPECT_EQ(p.networks[0].mask, ip(255, 255, 0, 0));
  EXPECT_EQ(p.networks[1].mask, 0xffffffffu);
  EXPECT_EQ(p.networks[2].mask, 0u);
  EXPECT_EQ(p.rules.size(), 4u);
}

TEST(OriginPolicy, BadRulesAreRefusedWithTheRuleNamed) {
  EXPECT_NE(error_of("thishost").find("'thishost' is neither this-host"), std::string::npos);
  EXPECT_NE(error_of("10.0.0.0/33").find("prefix length must be 0..32"), std::string::npos);
  EXPECT_NE(error_of("10.0.0.0/").find("prefix length"), std::string::npos);
  EXPECT_NE(error_of("10.0.0.0/-1").find("prefix length"), std::string::npos);
  EXPECT_NE(error_of("10.0.0.256").find("neither"), std::string::npos);
  EXPECT_NE(error_of("10.0.0.5/24").find("meant 10.0.0.0/24?"), std::string::npos) << "host bits beyond the prefix";
  EXPECT_EQ(error_of("10.0.0.0/24"), "");
}

TEST(OriginPolicy, DecidesOnTheAnnouncedAddresses) {
  const std::vector<uint32_t> local = {ip(127, 0, 0, 1), ip(10, 0, 0, 2)};
  const OriginPolicy host = parse_origin_policy({"this-host"});
  EXPECT_TRUE(origin_allowed(host, {ip(10, 0, 0, 2)}, local));
  EXPECT_TRUE(origin_allowed(host, {ip(127, 0, 0, 1)}, {}));
  EXPECT_FALSE(origin_allowed(host, {ip(10, 0, 0, 3)}, local)) << "another machine on the lab network";
  EXPECT_FALSE(origin_allowed(host, {}, local)) << "no IPv4 announced";
  EXPECT_TRUE(origin_allowed(host, {}, local, true)) << "a shared-memory locator: this host";
  EXPECT_TRUE(origin_allowed(host, {ip(10, 0, 0, 3), ip(10, 0, 0, 2)}, local)) << "any announced address counts";

  const OriginPolicy lab = parse_origin_policy({"10.0.0.0/29"});
  EXPECT_TRUE(origin_allowed(lab, {ip(10, 0, 0, 7)}, local));
  EXPECT_FALSE(origin_allowed(lab, {ip(10, 0, 0, 8)}, local));
  EXPECT_FALSE(origin_allowed(lab, {ip(127, 0, 0, 1)}, local)) << "this host is allowed only when listed";
  EXPECT_FALSE(origin_allowed(lab, {}, local, true));
}

TEST(OriginPolicy, PrintsAndFindsAddresses) {
  EXPECT_EQ(ipv4_text(ip(192, 0, 2, 10)), "192.0.2.10");
  bool loopback = false;
  for (uint32_t a : local_ipv4_addresses()) loopback = loopback || a == ip(127, 0, 0, 1);
  EXPECT_TRUE(loopback) << "lo is up on every Linux host";
}
