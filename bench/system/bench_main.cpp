// talus-bench (./talus bench): what each millisecond of the closed loop costs, in numbers, and
// how far it is from the transport's own floor measured in the same run (issue 14). Prints a
// table, or with --json one JSON object on stdout. Asserts nothing: these hosts are shared.
//
// Sections (each run of real processes uses a private copy of config/ and its own domain):
//   laws         talus-bench-laws (Google Benchmark): per-law answer time, offline rig tick
//   floor        talus-bench-pingpong ping/pong: the closed loop's types, QoS, transports and
//                wait path, nothing else
//   closed_loop  talus-launch with recorder, supervisor, bridge (sim-sea) and controller, armed:
//                bridge publish of sample k -> bridge receipt of the command answering k
//                (talus-bridge --stats-json), ticks/s, deadline misses, CPU and RSS per process
//   variants     the bridge's tick jitter and deadline misses with and without SCHED_FIFO and
//                CPU pinning, without the recorder, and with a CPU hog per core beside it
//   soak         (--soak-s) RSS growth of every process over a long armed run
#include <sys/utsname.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "talus/child_process.hpp"
#include "talus/clock.hpp"
#include "talus/process.hpp"
#include "talus/system_config.hpp"

using namespace talus;
using json = nlohmann::json;
namespace fs = std::filesystem;
using namespace std::chrono_literals;

namespace {

struct Options {
  bool quick = false, as_json = false;
  double seconds = 60, variant_seconds = 10, soak_s = 0, warmup_s = 6;
  bool soak_realtime = false;  // the soak with SCHED_FIFO (bridge.yaml's realtime policy) on
  int soak_hogs = 0;           // CPU hogs beside the soak
  std::vector<std::string> sections = {"laws", "floor", "closed_loop", "variants"};
};

std::string bin_dir() { return fs::canonical("/proc/self/exe").parent_path().string(); }
std::string bin(const std::string& name) { return bin_dir() + "/" + name; }

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
void write_text(const fs::path& p, const std::string& s) {
  std::ofstream out(p);
  out << s;
  if (!out) throw std::runtime_error(p.string() + ": cannot write");
}
// `from` must be in the file: a bench silently running the shipped settings would mislead.
void edit(const fs::path& p, const std::string& from, const std::string& to) {
  std::string s = read_text(p);
  const auto pos = s.find(from);
  if (pos == std::string::npos) throw std::runtime_error(p.string() + ": expected text not found: " + from);
  s.replace(pos, from.size(), to);
  write_text(p, s);
}

// realtime.sched_fifo of a process config ("auto", "true" or "false"), as written.
std::string realtime_word(const fs::path& p) {
  const config::ConfigNode root = config::ConfigNode::load_file(p.string());
  const auto rt = root.optional_child("realtime");
  if (!rt) return "false";
  return rt->optional<std::string>("sched_fifo", "false");
}

// Sets realtime.sched_fifo of a process config to `value`, whatever it was.
void set_sched_fifo(const fs::path& p, const std::string& value) {
  std::string s = read_text(p);
  const std::string key = "sched_fifo: ";
  const auto pos = s.find(key);
  if (pos == std::string::npos) throw std::runtime_error(p.string() + ": no " + key);
  const auto end = s.find_first_of(" \n#", pos + key.size());
  s.replace(pos + key.size(), end - pos - key.size(), value);
  write_text(p, s);
}

// A process's CPU time [s] and resident memory [KiB] from /proc.
struct ProcSample {
  double cpu_s = 0;
  long rss_kib = 0;
  int threads = 0;
  bool ok = false;
};
ProcSample sample_proc(pid_t pid) {
  ProcSample s;
  const std::string stat = read_text("/proc/" + std::to_string(pid) + "/stat");
  const auto r = stat.rfind(')');
  if (r == std::string::npos) return s;
  std::istringstream f(stat.substr(r + 2));
  std::vector<std::string> v;
  for (std::string x; f >> x;) v.push_back(x);
  if (v.size() < 20) return s;
  const double tck = static_cast<double>(sysconf(_SC_CLK_TCK));
  s.cpu_s = (std::stod(v[11]) + std::stod(v[12])) / tck;  // utime, stime (fields 14, 15)
  s.threads = std::stoi(v[17]);
  std::istringstream st(read_text("/proc/" + std::to_string(pid) + "/status"));
  for (std::string l; std::getline(st, l);) {
    if (l.rfind("VmRSS:", 0) == 0) s.rss_kib = std::stol(l.substr(6));
  }
  s.ok = true;
  return s;
}

// Busy threads beside the system under test (normal priority).
class CpuHog {
 public:
  explicit CpuHog(int n) {
    for (int i = 0; i < n; ++i) {
      threads_.emplace_back([this] {
        volatile uint64_t x = 0;
        while (!stop_) x = x + 1;
      });
    }
  }
  ~CpuHog() {
    stop_ = true;
    for (auto& t : threads_) t.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::vector<std::thread> threads_;
};

struct Variant {
  std::string name;
  // SCHED_FIFO for bridge, controller and supervisor: "shipped" (the config files' own
  // realtime.sched_fifo), "true" or "false".
  std::string sched_fifo = "shipped";
  int cpu = -1;
  bool recorder = true;
  int hogs = 0;
};

class Bench {
 public:
  explicit Bench(Options o) : o_(std::move(o)) {
    work_ = fs::temp_directory_path() / ("talus-bench-" + std::to_string(getpid()));
    fs::remove_all(work_);
    fs::create_directories(work_);
    const char* cd = getenv("TALUS_CONFIG_DIR");
    base_config_ = cd && *cd ? cd : default_config_dir();
    domain_ = 120 + static_cast<int>(getpid() % 90);
  }
  ~Bench() {
    std::error_code ec;
    fs::remove_all(work_, ec);
  }

  json run() {
    json out;
    out["host"] = host();
    out["settings"] = {{"seconds", o_.seconds},
                       {"variant_seconds", o_.variant_seconds},
                       {"warmup_s", o_.warmup_s},
                       {"quick", o_.quick},
                       {"rate_hz", 1000},
                       {"transports", "config/fastdds_profiles.xml: SHM + UDPv4 (data-sharing inert in Fast DDS 2.9)"},
                       {"wait", "WaitSet on the reader (bus::ReaderBase::wait), as bridge and controller"},
                       {"domain_id", domain_}};
    auto has = [&](const char* s) { return std::find(o_.sections.begin(), o_.sections.end(), s) != o_.sections.end(); };
    if (has("laws")) out["laws"] = laws();
    if (has("floor")) out["floor"] = floor(o_.seconds, Variant{"floor"});
    if (has("closed_loop")) {
      json cl = closed_loop(Variant{"shipped settings"}, o_.seconds, true);
      out["processes"] = cl["processes"];
      cl.erase("processes");
      out["closed_loop"] = cl;
    }
    if (out.contains("floor") && out.contains("closed_loop")) {
      const json &c = out["closed_loop"], &f = out["floor"];
      auto ratio = [&](const char* k) {
        return f[k].get<double>() > 0 ? c[k].get<double>() / f[k].get<double>() : 0.0;
      };
      out["ratio_to_floor"] = {{"p50", ratio("p50_us")},
                               {"p90", ratio("p90_us")},
                               {"p99", ratio("p99_us")},
                               {"p999", ratio("p999_us")},
                               {"max", ratio("max_us")}};
    }
    if (has("variants")) {
      const int cores = static_cast<int>(std::thread::hardware_concurrency());
      const int last_cpu = std::max(0, cores - 1);
      json vs = json::array();
      std::vector<Variant> variants = {
          Variant{"SCHED_OTHER", "false", -1, true, 0},
          Variant{"SCHED_FIFO 80", "true", -1, true, 0},
          Variant{"SCHED_FIFO 80, pinned to CPU " + std::to_string(last_cpu), "true", last_cpu, true, 0},
          Variant{"SCHED_OTHER, no recorder", "false", -1, false, 0},
          Variant{"SCHED_OTHER, " + std::to_string(cores) + " CPU hogs", "false", -1, true, cores},
          Variant{"SCHED_FIFO 80, " + std::to_string(cores) + " CPU hogs", "true", -1, true, cores}};
      if (o_.quick) variants = {variants[1], variants[5]};  // each kind of setting once, briefly
      for (const Variant& v : variants) {
        json r = closed_loop(v, o_.variant_seconds, false);
        r.erase("processes");
        vs.push_back(r);
      }
      out["variants"] = vs;
    }
    if (o_.soak_s > 0) out["soak"] = soak(o_.soak_s);
    return out;
  }

 private:
  json host() const {
    utsname u{};
    uname(&u);
    double load[3] = {0, 0, 0};
    getloadavg(load, 3);
    std::string model;
    std::istringstream ci(read_text("/proc/cpuinfo"));
    for (std::string l; std::getline(ci, l);) {
      if (l.rfind("model name", 0) == 0) {
        model = l.substr(l.find(':') + 2);
        break;
      }
    }
    return {{"hostname", hostname()},
            {"cores", std::thread::hardware_concurrency()},
            {"cpu", model},
            {"kernel", std::string(u.sysname) + " " + u.release},
            {"load_average_1min_at_start", load[0]},
            {"scheduling_permitted", can_fifo()}};
  }
  static bool can_fifo() {
    sched_param p{};
    p.sched_priority = 1;
    int policy = 0;
    sched_param old{};
    pthread_getschedparam(pthread_self(), &policy, &old);
    const bool ok = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p) == 0;
    if (ok) pthread_setschedparam(pthread_self(), policy, &old);
    return ok;
  }

  std::map<std::string, std::string> env(const fs::path& config) const {
    return {{"TALUS_DOMAIN_ID", std::to_string(domain_)}, {"TALUS_CONFIG_DIR", config.string()}};
  }

  // A private copy of config/ for one run: a cold winding model (the shipped fail-safe start
  // waits ~9 s before arming), the variant's realtime settings, and a bench manifest.
  fs::path make_config(const std::string& tag, const Variant& v) {
    fs::path dir = work_ / tag / "config";
    fs::create_directories(dir.parent_path());
    fs::copy(base_config_, dir, fs::copy_options::recursive);
    edit(dir / "safety.yaml", "    initial_fraction: 1.0", "    initial_fraction: 0.0");
    // The variant decides the scheduling of all three processes.
    for (const char* f : {"bridge.yaml", "controller.yaml", "safety.yaml"}) {
      if (v.sched_fifo != "shipped") set_sched_fifo(dir / f, v.sched_fifo);
    }
    if (v.cpu >= 0) edit(dir / "bridge.yaml", "  cpu: -1 ", "  cpu: " + std::to_string(v.cpu) + " ");
    std::ostringstream m;
    m << "name: bench\nprocesses:\n";
    if (v.recorder) {
      m << "  - name: recorder\n    program: talus-record\n    args: [\"--output-dir\", \"${TRIAL_DIR}\", \"--trial\", "
           "\"bench\", \"--subject\", \"simulated\", \"--weight\", \"80\", \"--law\", \"adaptive_backstepping\", "
           "\"--operator\", \"talus-bench\"]\n";
    }
    m << "  - name: supervisor\n    program: talus-supervisor\n"
      << "  - name: bridge-left\n    program: talus-bridge\n    args: [\"--device\", \"left\", \"--stats-json\", "
         "\"${TRIAL_DIR}/bridge-stats.json\", \"--stats-after\", \""
      << o_.warmup_s << "\"]\n"
      << "  - name: controller-left\n    program: talus-controller\n    args: [\"--device\", \"left\", "
         "\"--stats-json\", "
         "\"${TRIAL_DIR}/controller-stats.json\", \"--stats-after\", \""
      << o_.warmup_s << "\"]\n"
      << "require_heartbeats: [supervisor, bridge, controller]\narm: true\n";
    write_text(dir / "launch" / "bench.yaml", m.str());
    return dir;
  }

  json laws() {
    if (!fs::exists(bin("talus-bench-laws"))) {
      say("laws: skipped, talus-bench-laws is not built (libbenchmark-dev missing)");
      return json::array();
    }
    say("laws: talus-bench-laws (Google Benchmark)");
    const fs::path out = work_ / "laws.json";
    ChildProcess p({bin("talus-bench-laws"), "--benchmark_format=json", "--benchmark_out=" + out.string(),
                    "--benchmark_out_format=json", o_.quick ? "--benchmark_min_time=0.05" : "--benchmark_min_time=0.5"},
                   {{"TALUS_CONFIG_DIR", base_config_}});
    if (p.wait(300s) != 0) throw std::runtime_error("talus-bench-laws failed:\n" + p.output());
    const json j = json::parse(read_text(out));
    json r = json::array();
    for (const auto& b : j.at("benchmarks")) {
      const double unit = b.value("time_unit", "ns") == "us" ? 1.0 : b.value("time_unit", "ns") == "ms" ? 1e3 : 1e-3;
      const double us = b.at("real_time").get<double>() * unit;
      // "DeviceAnswer/0/iterations:20000/manual_time" -> "DeviceAnswer/0/manual_time": the
      // fixed iteration count is how it is run, not what it is.
      std::string name = b.at("name").get<std::string>();
      if (const auto at = name.find("/iterations:"); at != std::string::npos) {
        const auto next = name.find('/', at + 1);
        name.erase(at, next == std::string::npos ? std::string::npos : next - at);
      }
      json e = {{"name", name}, {"label", b.value("label", "")}, {"us_per_step", us}};
      if (b.at("name").get<std::string>().rfind("RigTick", 0) == 0) e["sim_s_per_wall_s"] = 1e3 / us;
      r.push_back(e);
    }
    return r;
  }

  json floor(double seconds, const Variant& v) {
    say("floor: talus-bench-pingpong for " + std::to_string(static_cast<int>(seconds)) + " s");
    const fs::path cfg = make_config("floor", v);
    const fs::path stats = work_ / "floor" / "ping.json";
    // --seconds 0: until stopped (its default, 10 s, left every ping after the 10th second
    // unanswered and counted late in floors of 20 s and more; their percentiles were then the
    // first 10 s only).
    ChildProcess pong(
        {bin("talus-bench-pingpong"), "pong", "--seconds", "0", "--realtime", realtime_word(cfg / "bridge.yaml")},
        env(cfg), (work_ / "floor" / "pong.log").string());
    std::vector<std::string> ping{bin("talus-bench-pingpong"), "ping",         "--seconds",
                                  std::to_string(seconds),     "--stats-json", stats.string()};
    // The floor runs with the scheduling the closed loop gets (bridge.yaml's policy).
    const std::string rt = realtime_word(cfg / "bridge.yaml");
    ping.insert(ping.end(), {"--realtime", rt});
    ChildProcess p(ping, env(cfg), (work_ / "floor" / "ping.log").string());
    if (p.wait(std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000) + 60000)) != 0) {
      throw std::runtime_error("talus-bench-pingpong ping failed:\n" + p.output());
    }
    pong.stop();
    const json s = json::parse(read_text(stats));
    json r = s.at("closed_loop");
    r["ticks_per_s"] = s.at("ticks_per_s");
    r["deadline_misses"] = s.at("deadline_misses");
    r["answers_late"] = s.at("answers_late");
    r["tick_jitter"] = s.at("tick_jitter");
    r["settings"] = {{"realtime", realtime_word(cfg / "bridge.yaml")}, {"seconds", seconds}};
    r["idle_loop"] = idle_loop(cfg, std::min(seconds, 20.0));
    return r;
  }

  // The same periodic loop at the bridge's priority with nothing in it: the deadline misses
  // this machine gives any 1 kHz loop, against which the bridge's are read.
  json idle_loop(const fs::path& cfg, double seconds) {
    say("floor: the periodic loop alone for " + std::to_string(static_cast<int>(seconds)) + " s");
    const fs::path stats = work_ / "floor" / "idle.json";
    ChildProcess p({bin("talus-bench-pingpong"), "idle", "--seconds", std::to_string(seconds), "--realtime",
                    realtime_word(cfg / "bridge.yaml"), "--stats-json", stats.string()},
                   env(cfg), (work_ / "floor" / "idle.log").string());
    if (p.wait(std::chrono::milliseconds(static_cast<int64_t>(seconds * 1000) + 30000)) != 0) {
      throw std::runtime_error("talus-bench-pingpong idle failed:\n" + p.output());
    }
    const json s = json::parse(read_text(stats));
    return {{"seconds", seconds},
            {"ticks_per_s", s.at("ticks_per_s")},
            {"deadline_misses", s.at("deadline_misses")},
            {"tick_jitter", s.at("tick_jitter")}};
  }

  json closed_loop(const Variant& v, double seconds, bool per_process) {
    say("closed loop (" + v.name + ") for " + std::to_string(static_cast<int>(seconds)) + " s");
    const std::string tag = "run" + std::to_string(++runs_);
    const fs::path cfg = make_config(tag, v);
    const fs::path trials = work_ / tag / "trials";
    std::unique_ptr<CpuHog> hog;
    if (v.hogs) hog = std::make_unique<CpuHog>(v.hogs);
    ChildProcess launch({bin("talus-launch"), (cfg / "launch" / "bench.yaml").string(), "--duration",
                         std::to_string(seconds + o_.warmup_s), "--trials-dir", trials.string()},
                        env(cfg), (work_ / tag / "launch.log").string());
    // Per-process CPU and RSS over the measured window, from /proc.
    std::map<std::string, pid_t> pids;
    std::map<std::string, ProcSample> first, last;
    const int64_t t0 = monotonic_ns();
    double window_s = 0;
    while (launch.running()) {
      std::this_thread::sleep_for(200ms);
      const double t = static_cast<double>(monotonic_ns() - t0) * 1e-9;
      // Until the window opens: the launcher starts its processes one after another, and the
      // bridge and controller come after the recorder and supervisor.
      if (first.empty()) pids = started_pids(launch.output());
      if (first.empty() && t > o_.warmup_s + 1.0 && !pids.empty()) {
        for (const auto& [n, p] : pids) first[n] = sample_proc(p);
        window_s = -t;
      }
      if (!first.empty() && t < o_.warmup_s + seconds) {
        for (const auto& [n, p] : pids) {
          const ProcSample s = sample_proc(p);
          if (s.ok) last[n] = s;
        }
        window_s = 0;
        window_end_ = t;
      }
    }
    hog.reset();
    const int rc = launch.exit_code();
    const fs::path stats = find_file(trials, "bridge-stats.json");
    if (stats.empty())
      throw std::runtime_error("closed loop: no bridge-stats.json (talus-launch exit " + std::to_string(rc) + ")\n" +
                               launch.output());
    const json s = json::parse(read_text(stats));
    json r = s.at("closed_loop");
    r["ticks_per_s"] = s.at("ticks_per_s");
    r["deadline_misses"] = s.at("deadline_misses");
    r["skipped_periods"] = s.at("skipped_periods");
    r["answers_late"] = s.at("answers_late");
    r["tick_jitter"] = s.at("tick_jitter");
    r["settings"] = {{"name", v.name},
                     {"sched_fifo", v.sched_fifo == "shipped" ? realtime_word(cfg / "bridge.yaml") : v.sched_fifo},
                     {"cpu", v.cpu},
                     {"recorder", v.recorder},
                     {"cpu_hogs", v.hogs},
                     {"seconds", seconds},
                     {"realtime_applied", s.at("realtime").at("applied")}};
    r["launch_exit"] = rc;
    // Every trip the launcher reported (the supervisor's latched reason) and its summary's
    // problem lines, so a run that ends non-zero says why, with or without a trip.
    json trips = json::array(), problems = json::array();
    std::istringstream lines(launch.output());
    for (std::string l; std::getline(lines, l);) {
      if (l.rfind("talus-launch: TRIPPED: ", 0) == 0) trips.push_back(l.substr(std::string("talus-launch: ").size()));
      if (l.rfind("  problem ", 0) == 0) problems.push_back(l.substr(2));
    }
    r["trips"] = trips;
    r["problems"] = problems;
    // operator new calls on the 1 kHz threads of the real processes (talus/heap_count.hpp), the
    // DDS write and take included, over the measured window.
    json heap = {{"bridge_tick_allocations", s.at("tick_heap_allocations")},
                 {"bridge_ticks", s.at("ticks")},
                 {"bridge_per_tick", s.at("ticks").get<double>() > 0
                                         ? s.at("tick_heap_allocations").get<double>() / s.at("ticks").get<double>()
                                         : 0.0}};
    if (const fs::path cs = find_file(trials, "controller-stats.json"); !cs.empty()) {
      const json c = json::parse(read_text(cs));
      heap["controller_answer_allocations"] = c.at("answer_heap_allocations");
      heap["controller_answers"] = c.at("answers");
      heap["controller_per_answer"] =
          c.at("answers").get<double>() > 0
              ? c.at("answer_heap_allocations").get<double>() / c.at("answers").get<double>()
              : 0.0;
      // ControllerStates the controller's writer thread could not take in time (a full ring,
      // talus/deferred_writer.hpp): telemetry lost, never a command.
      r["controller_states_not_published"] = c.value("states_not_published", uint64_t{0});
    }
    r["heap_allocations"] = heap;
    if (per_process) {
      const double ticks_per_s = s.at("ticks_per_s").get<double>();
      json ps = json::array();
      for (const auto& [n, a] : first) {
        if (!last.count(n)) continue;
        const ProcSample& b = last.at(n);
        const double span = window_end_ - (o_.warmup_s + 1.0);
        const double cpu = b.cpu_s - a.cpu_s;
        ps.push_back({{"name", n},
                      {"cpu_percent", span > 0 ? 100.0 * cpu / span : 0.0},
                      {"cpu_us_per_tick", span > 0 && ticks_per_s > 0 ? cpu / span / ticks_per_s * 1e6 : 0.0},
                      {"rss_kib", b.rss_kib},
                      {"rss_growth_kib", b.rss_kib - a.rss_kib},
                      {"threads", b.threads},
                      {"window_s", span}});
      }
      r["processes"] = ps;
    }
    (void)window_s;
    return r;
  }

  json soak(double seconds) {
    say("soak: " + std::to_string(static_cast<int>(seconds)) + " s armed, RSS per process");
    Variant v{"soak"};
    if (o_.soak_realtime) v.sched_fifo = "true";
    v.hogs = o_.soak_hogs;
    json r = closed_loop(v, seconds, true);
    return {{"seconds", seconds},
            {"processes", r["processes"]},
            {"ticks_per_s", r["ticks_per_s"]},
            {"deadline_misses", r["deadline_misses"]},
            {"settings", r["settings"]},
            {"trips", r["trips"]},
            {"problems", r["problems"]},
            {"launch_exit", r["launch_exit"]}};
  }

  static std::map<std::string, pid_t> started_pids(const std::string& out) {
    std::map<std::string, pid_t> m;
    std::istringstream lines(out);
    for (std::string l; std::getline(lines, l);) {
      const std::string tag = "talus-launch: started ";
      const auto a = l.find(tag), p = l.find(" (pid ");
      if (a == std::string::npos || p == std::string::npos) continue;
      m[l.substr(a + tag.size(), p - a - tag.size())] = static_cast<pid_t>(std::stol(l.substr(p + 6)));
    }
    return m;
  }
  static fs::path find_file(const fs::path& dir, const std::string& name) {
    if (!fs::exists(dir)) return {};
    for (const auto& e : fs::recursive_directory_iterator(dir)) {
      if (e.path().filename() == name) return e.path();
    }
    return {};
  }
  void say(const std::string& s) const { std::cerr << "talus-bench: " << s << std::endl; }

  Options o_;
  fs::path work_, base_config_;
  int domain_ = 0;
  int runs_ = 0;
  double window_end_ = 0;
};

std::string f1(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", v);
  return b;
}

void print_table(const json& r) {
  auto& o = std::cout;
  o << "\n== talus-bench on " << r["host"]["hostname"].get<std::string>() << ": " << r["host"]["cores"] << " cores, "
    << r["host"]["kernel"].get<std::string>() << ", load " << f1(r["host"]["load_average_1min_at_start"]) << "\n";
  auto lat = [&](const std::string& name, const json& j) {
    char b[256];
    std::snprintf(b, sizeof b, "  %-34s %8.1f %8.1f %8.1f %8.1f %9.1f %9.1f %7llu %7llu\n", name.c_str(),
                  j["p50_us"].get<double>(), j["p90_us"].get<double>(), j["p99_us"].get<double>(),
                  j["p999_us"].get<double>(), j["max_us"].get<double>(), j["ticks_per_s"].get<double>(),
                  static_cast<unsigned long long>(j["deadline_misses"].get<uint64_t>()),
                  static_cast<unsigned long long>(j["answers_late"].get<uint64_t>()));
    o << b;
  };
  if (r.contains("floor") || r.contains("closed_loop")) {
    o << "\n  sample -> answer [us]                   p50      p90      p99     p99.9       max   ticks/s  missed    "
         "late\n";
    if (r.contains("floor")) lat("floor (raw Fast DDS ping-pong)", r["floor"]);
    if (r.contains("closed_loop")) lat("closed loop (bridge->controller)", r["closed_loop"]);
    if (r.contains("ratio_to_floor")) {
      char b[160];
      std::snprintf(
          b, sizeof b,
          "  closed loop / floor:               p50 x%.2f, p90 x%.2f, p99 x%.2f (targets: p50 <= 1.3, p99 <= 2)\n",
          r["ratio_to_floor"]["p50"].get<double>(), r["ratio_to_floor"]["p90"].get<double>(),
          r["ratio_to_floor"]["p99"].get<double>());
      o << b;
    }
    if (r.contains("floor") && r["floor"].contains("idle_loop")) {
      const json& i = r["floor"]["idle_loop"];
      char b[200];
      std::snprintf(
          b, sizeof b,
          "  the periodic loop alone (no DDS), %.0f s: %llu missed deadlines, jitter p99 %.1f us, max %.1f us\n",
          i["seconds"].get<double>(), static_cast<unsigned long long>(i["deadline_misses"].get<uint64_t>()),
          i["tick_jitter"]["p99_us"].get<double>(), i["tick_jitter"]["max_us"].get<double>());
      o << b;
    }
  }
  if (r.contains("variants")) {
    o << "\n  bridge tick [us]                      jitter p50   p99      max   ticks/s  missed  closed-loop p50   "
         "p99\n";
    for (const auto& v : r["variants"]) {
      char b[256];
      std::snprintf(b, sizeof b, "  %-36s %8.1f %8.1f %8.1f %9.1f %7llu %12.1f %8.1f%s\n",
                    v["settings"]["name"].get<std::string>().c_str(), v["tick_jitter"]["p50_us"].get<double>(),
                    v["tick_jitter"]["p99_us"].get<double>(), v["tick_jitter"]["max_us"].get<double>(),
                    v["ticks_per_s"].get<double>(),
                    static_cast<unsigned long long>(v["deadline_misses"].get<uint64_t>()), v["p50_us"].get<double>(),
                    v["p99_us"].get<double>(),
                    v["settings"]["realtime_applied"].get<bool>() ? "" : "  (realtime not permitted)");
      o << b;
    }
  }
  if (r.contains("processes")) {
    o << "\n  process                 CPU %   CPU us/tick   RSS MiB   growth KiB  threads\n";
    for (const auto& p : r["processes"]) {
      char b[200];
      std::snprintf(b, sizeof b, "  %-22s %6.1f %12.1f %9.1f %11ld %8d\n", p["name"].get<std::string>().c_str(),
                    p["cpu_percent"].get<double>(), p["cpu_us_per_tick"].get<double>(),
                    p["rss_kib"].get<long>() / 1024.0, p["rss_growth_kib"].get<long>(), p["threads"].get<int>());
      o << b;
    }
  }
  if (r.contains("closed_loop") && r["closed_loop"].contains("heap_allocations")) {
    const json& h = r["closed_loop"]["heap_allocations"];
    o << "\n  operator new on the 1 kHz threads: bridge " << h["bridge_tick_allocations"] << " in " << h["bridge_ticks"]
      << " ticks";
    if (h.contains("controller_answers"))
      o << ", controller " << h["controller_answer_allocations"] << " in " << h["controller_answers"] << " answers";
    o << " (target 0)\n";
    if (r["closed_loop"].contains("controller_states_not_published"))
      o << "  ControllerState not published (the controller's hand-over ring was full): "
        << r["closed_loop"]["controller_states_not_published"] << "\n";
  }
  if (r.contains("laws")) {
    o << "\n  step [us]                                 per step   sim s / wall s\n";
    for (const auto& l : r["laws"]) {
      char b[200];
      std::snprintf(b, sizeof b, "  %-40s %9.2f %s\n",
                    (l["name"].get<std::string>() + " " + l["label"].get<std::string>()).c_str(),
                    l["us_per_step"].get<double>(),
                    l.contains("sim_s_per_wall_s") ? f1(l["sim_s_per_wall_s"].get<double>()).c_str() : "");
      o << b;
    }
  }
  if (r.contains("soak")) {
    o << "\n  soak " << r["soak"]["seconds"] << " s: RSS growth per process [KiB]:";
    for (const auto& p : r["soak"]["processes"]) o << " " << p["name"].get<std::string>() << " " << p["rss_growth_kib"];
    o << "\n  soak settings " << r["soak"]["settings"].dump() << ": " << r["soak"]["ticks_per_s"] << " ticks/s, "
      << r["soak"]["deadline_misses"] << " deadline misses, " << r["soak"]["trips"].size() << " trips";
    for (const auto& t : r["soak"]["trips"]) o << "\n    " << t.get<std::string>();
    for (const auto& t : r["soak"]["problems"]) o << "\n    " << t.get<std::string>();
    o << "\n";
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "talus-bench: closed-loop latency against the transport floor, tick jitter, law step times, CPU and RSS"};
  Options o;
  unsetenv("TALUS_REALTIME");  // each variant sets the scheduling of every process in its own config
  std::string sections;
  app.add_flag("--quick", o.quick, "every section, briefly (CI: under a minute)");
  app.add_flag("--json", o.as_json, "one JSON object on stdout instead of the table");
  app.add_option("--seconds", o.seconds, "closed loop and floor, each (default 60; --quick 5)");
  app.add_option("--variant-seconds", o.variant_seconds,
                 "each scheduling variant (default 10; --quick 2, two variants)");
  app.add_option("--soak-s", o.soak_s, "also an armed soak this long for RSS growth (e.g. 600)");
  app.add_flag("--soak-realtime", o.soak_realtime, "the soak with SCHED_FIFO on (bridge.yaml's realtime policy)");
  app.add_option("--soak-hogs", o.soak_hogs, "CPU hogs beside the soak")->check(CLI::Range(0, 64));
  app.add_option("--sections", sections,
                 "comma list of laws,floor,closed_loop,variants (default: all; 'soak' with --soak-s: the soak alone)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (o.quick) {
    if (app.count("--seconds") == 0) o.seconds = 5;
    if (app.count("--variant-seconds") == 0) o.variant_seconds = 2;
    o.warmup_s = 3;
  }
  if (!sections.empty()) {
    o.sections.clear();
    std::istringstream ss(sections);
    for (std::string s; std::getline(ss, s, ',');) {
      if (s == "soak" && o.soak_s > 0) continue;  // the soak alone (it runs whenever --soak-s is given)
      if (s != "laws" && s != "floor" && s != "closed_loop" && s != "variants") {
        std::cerr << "talus-bench: unknown section '" << s
                  << "' (laws, floor, closed_loop, variants; soak with --soak-s)\n";
        return 2;
      }
      o.sections.push_back(s);
    }
  }
  try {
    Bench b(o);
    const json r = b.run();
    if (o.as_json) std::cout << r.dump(2) << "\n";
    else print_table(r);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "talus-bench: error: " << e.what() << "\n";
    return 1;
  }
}
