// The safety policy table (talus/safety/policy.hpp) against docs/safety.md and the monitor.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "talus/safety/names.hpp"
#include "talus/safety/policy.hpp"

using namespace talus;
using namespace talus::safety;

namespace {

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

// Rows "| rank | reason | trips when | default | source | clears | layer |" of the conditions table.
std::vector<std::vector<std::string>> conditions_table() {
  std::ifstream in(std::string(TALUS_SOURCE_DIR) + "/docs/safety.md");
  std::vector<std::vector<std::string>> rows;
  bool in_section = false;
  for (std::string line; std::getline(in, line);) {
    if (line.rfind("## ", 0) == 0) in_section = line.rfind("## Conditions", 0) == 0;
    if (!in_section || line.size() < 3 || line[0] != '|' || !std::isdigit(static_cast<unsigned char>(line[2])))
      continue;
    for (std::size_t k; (k = line.find("\\|")) != std::string::npos;) line.replace(k, 2, "/");  // escaped |x|
    std::vector<std::string> cells;
    std::stringstream ss(line.substr(1));
    for (std::string c; std::getline(ss, c, '|');) cells.push_back(trim(c));
    rows.push_back(cells);
  }
  return rows;
}

TEST(SafetyPolicy, DocsTableMatchesThePolicyTable) {
  const auto rows = conditions_table();
  ASSERT_EQ(rows.size(), kSafetyPolicy.size()) << "docs/safety.md: one conditions row per trip reason";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto& row = rows[i];
    const ReasonPolicy& p = kSafetyPolicy[i];
    SCOPED_TRACE("docs/safety.md conditions row " + std::to_string(i) + ": " + row[1]);
    ASSERT_EQ(row.size(), 7u);
    EXPECT_EQ(row[0], std::to_string(i)) << "rank";
    EXPECT_EQ(row[1], reason_name(p.reason)) << "reason in rank order";
    EXPECT_EQ(row[6], p.layers) << "layer";
    const bool at_reset = row[5] == "at the reset itself";
    EXPECT_EQ(at_reset, p.clears == Clears::AtReset) << "clears: " << row[5];
  }
}

TEST(SafetyPolicy, RanksAreStrictAndEstopsLatchEstopped) {
  for (std::size_t i = 0; i < kSafetyPolicy.size(); ++i) {
    EXPECT_EQ(reason_rank(kSafetyPolicy[i].reason), static_cast<int>(i)) << reason_name(kSafetyPolicy[i].reason);
  }
  EXPECT_EQ(reason_rank(msg::TRIP_NONE), static_cast<int>(kSafetyPolicy.size()));
  EXPECT_EQ(policy_of(msg::TRIP_NONE), nullptr);
  for (auto r : {msg::TRIP_HARDWARE_ESTOP, msg::TRIP_OPERATOR_ESTOP, msg::TRIP_SUPERVISOR_LOST}) {
    EXPECT_TRUE(is_estop_reason(r)) << reason_name(r);
  }
  int estops = 0;
  for (const auto& p : kSafetyPolicy) estops += p.latches == Latches::Estopped;
  EXPECT_EQ(estops, 3);
  EXPECT_FALSE(is_estop_reason(msg::TRIP_ANKLE_ANGLE));
  EXPECT_FALSE(is_estop_reason(msg::TRIP_NONE));
}

}  // namespace
