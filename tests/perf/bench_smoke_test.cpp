// ./talus bench --quick --json from the built tree: every section runs on real processes and
// the JSON carries what issue 14 names (percentiles of the closed loop and of the floor measured
// in the same run, tick rate, deadline misses, settings, host; per-process CPU and RSS; law
// step times). Numbers are printed, never judged: this host is shared.
#include <gtest/gtest.h>

#include <iostream>
#include <nlohmann/json.hpp>

#include "child_process.hpp"

using namespace talus;
using namespace talus::testing;
using json = nlohmann::json;

namespace {
void expect_latency(const json& j, const char* what) {
  for (const char* k : {"p50_us", "p90_us", "p99_us", "p999_us", "max_us", "ticks_per_s", "deadline_misses"}) {
    ASSERT_TRUE(j.contains(k)) << what << " lacks " << k;
  }
  EXPECT_GT(j["count"].get<uint64_t>(), 100u) << what << ": answered samples";
  EXPECT_GT(j["p50_us"].get<double>(), 0.0) << what;
  EXPECT_LE(j["p50_us"].get<double>(), j["p99_us"].get<double>()) << what;
  EXPECT_LE(j["p99_us"].get<double>(), j["max_us"].get<double>()) << what;
  EXPECT_GT(j["ticks_per_s"].get<double>(), 100.0) << what;
}
}  // namespace

TEST(Bench, QuickJsonHasEverySection) {
  auto env = test_env(unique_domain_id());
  env["TALUS_CONFIG_DIR"] = std::string(TALUS_SOURCE_DIR) + "/config";
  const std::string out_file = "/tmp/talus-bench-smoke-" + std::to_string(getpid()) + ".log";
  ChildProcess p({bin("talus-bench"), "--quick", "--json"}, env, out_file);
  const int rc = p.wait(std::chrono::minutes(5));
  const std::string out = p.output();
  ASSERT_EQ(rc, 0) << out;
  // stdout and stderr share the log: the JSON object is the last thing printed.
  const auto start = out.find("\n{");
  ASSERT_NE(start, std::string::npos) << out;
  const json r = json::parse(out.substr(start + 1));
  for (const char* k :
       {"host", "settings", "laws", "floor", "closed_loop", "ratio_to_floor", "variants", "processes"}) {
    ASSERT_TRUE(r.contains(k)) << k << "\n" << out;
  }
  EXPECT_GE(r["host"]["cores"].get<int>(), 1);
  EXPECT_FALSE(r["host"]["kernel"].get<std::string>().empty());
  expect_latency(r["floor"], "floor");
  expect_latency(r["closed_loop"], "closed loop");
  // The platform's own deadline floor: the periodic loop alone, with the bridge's scheduling.
  const json& idle = r["floor"]["idle_loop"];
  EXPECT_GT(idle["ticks_per_s"].get<double>(), 500.0) << idle.dump();
  EXPECT_TRUE(idle["deadline_misses"].is_number_unsigned()) << idle.dump();
  EXPECT_GT(idle["tick_jitter"]["max_us"].get<double>(), 0.0) << idle.dump();
  EXPECT_TRUE(r["closed_loop"]["settings"].contains("sched_fifo"));
  // operator new on the real processes' 1 kHz threads, counted (the number is reported, not judged).
  const json& heap = r["closed_loop"]["heap_allocations"];
  EXPECT_GT(heap["bridge_ticks"].get<uint64_t>(), 0u) << heap.dump();
  EXPECT_TRUE(heap["bridge_tick_allocations"].is_number_unsigned()) << heap.dump();
  EXPECT_GT(heap["controller_answers"].get<uint64_t>(), 0u) << heap.dump();
  EXPECT_TRUE(heap["controller_answer_allocations"].is_number_unsigned()) << heap.dump();
  // ControllerStates lost to a full hand-over ring, counted (reported, not judged).
  EXPECT_TRUE(r["closed_loop"]["controller_states_not_published"].is_number_unsigned()) << r["closed_loop"].dump();
  // Why a run ended non-zero: the launcher's trips and summary problems, as lists.
  EXPECT_TRUE(r["closed_loop"]["trips"].is_array());
  EXPECT_TRUE(r["closed_loop"]["problems"].is_array());
  ASSERT_GE(r["variants"].size(), 2u);
  for (const auto& v : r["variants"]) expect_latency(v, v["settings"]["name"].get<std::string>().c_str());
  std::set<std::string> procs;
  for (const auto& p : r["processes"]) {
    procs.insert(p["name"].get<std::string>());
    EXPECT_GT(p["rss_kib"].get<long>(), 1000) << p.dump();
    EXPECT_GT(p["cpu_us_per_tick"].get<double>(), 0.0) << p.dump();
  }
  for (const char* n : {"bridge-left", "controller-left", "supervisor", "recorder"}) EXPECT_EQ(procs.count(n), 1u) << n;
  std::set<std::string> laws;
  for (const auto& l : r["laws"]) {
    laws.insert(l["name"].get<std::string>());
    EXPECT_GT(l["us_per_step"].get<double>(), 0.0) << l.dump();
  }
  for (const char* n : {"AdaptiveAnswer/1/manual_time", "AdaptiveAnswer/3/manual_time", "DeviceAnswer/1/manual_time",
                        "DeviceAnswer/2/manual_time", "RigTick/0"}) {
    EXPECT_EQ(laws.count(n), 1u) << n;
  }
  std::cout << "closed loop p50 " << r["closed_loop"]["p50_us"] << " us, floor p50 " << r["floor"]["p50_us"]
            << " us (printed, not judged)\n";
}
