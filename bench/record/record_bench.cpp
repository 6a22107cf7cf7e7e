// talus-record-bench: every Talus topic of both devices at 1 kHz into a real talus-record
// process over real DDS, for --duration seconds. Prints what the recorder received, dropped
// and wrote, its memory over time (bounded?) and CPU, and the file's size and compression.
//   talus-record-bench --duration 3600 [--rate-hz 1000] [--compression zstd] [--keep]
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <sstream>
#include <thread>
#include <type_traits>

#include "contract_samples.hpp"
#include "talus/bus.hpp"
#include "talus/clock.hpp"
#include "talus/loop.hpp"
#include "talus/mcap/reader.hpp"
#include "talus/process.hpp"

using namespace talus;

namespace {

struct ProcStats {
  long rss_kib = 0;
  double cpu_s = 0;
};

ProcStats proc_stats(pid_t pid) {
  ProcStats s;
  std::ifstream st("/proc/" + std::to_string(pid) + "/status");
  for (std::string l; std::getline(st, l);) {
    if (l.rfind("VmRSS:", 0) == 0) s.rss_kib = std::stol(l.substr(6));
  }
  std::ifstream f("/proc/" + std::to_string(pid) + "/stat");
  std::string all((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const auto close = all.rfind(')');
  if (close != std::string::npos) {
    std::istringstream in(all.substr(close + 2));
    std::string tok;
    long utime = 0, stime = 0;
    for (int i = 3; i <= 15 && in >> tok; ++i) {
      if (i == 14) utime = std::stol(tok);
      if (i == 15) stime = std::stol(tok);
    }
    s.cpu_s = static_cast<double>(utime + stime) / static_cast<double>(sysconf(_SC_CLK_TCK));
  }
  return s;
}

struct Publisher {
  virtual ~Publisher() = default;
  virtual void publish(uint64_t n) = 0;
};

// Every field filled once (contract_samples.cpp); per cycle only the sequence field moves,
// so the publisher's own cost stays small next to what is measured.
void set_index(msg::SensorSample& m, uint64_t n) { m.sequence_number(n); }
void set_index(msg::ActuatorCommand& m, uint64_t n) { m.sequence_number(n); }
void set_index(msg::ControllerState& m, uint64_t n) { m.sequence_number(n); }
void set_index(msg::SafetyStatus& m, uint64_t n) { m.sequence_number(n); }
void set_index(msg::SafetyEvent& m, uint64_t n) { m.sequence_number(n); }
void set_index(msg::OperatorRequest& m, uint64_t n) { m.request_id(n); }
void set_index(msg::OperatorResponse& m, uint64_t n) { m.request_id(n); }
void set_index(msg::Heartbeat& m, uint64_t n) { m.counter(n); }

template <typename T>
struct TypedPublisher : Publisher {
  TypedPublisher(bus::Participant& p, const Topic<T>& t, msg::DeviceId, bool) : w(p.writer(t)) {
    testing::fill(sample, 1);
    if constexpr (std::is_same_v<T, msg::Heartbeat>) {
      sample.instance("bench");  // one publisher: one heartbeat identity
      sample.pid(static_cast<uint32_t>(getpid()));
      sample.host("bench");
    }
  }
  void publish(uint64_t n) override {
    set_index(sample, n);
    w->write(sample);
  }
  std::unique_ptr<bus::Writer<T>> w;
  T sample;
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"talus-record-bench: every topic at 1 kHz into talus-record; prints drops, memory, CPU, size"};
  CommonOptions common;
  add_common_options(app, common);
  double duration = 3600, rate = 1000;
  std::string compression = "zstd", out_dir = "/tmp";
  bool keep = false;
  app.add_option("--duration", duration, "seconds of publishing");
  app.add_option("--rate-hz", rate, "samples per second on every topic");
  app.add_option("--compression", compression, "none | lz4 | zstd")->check(CLI::IsMember({"none", "lz4", "zstd"}));
  app.add_option("--out-dir", out_dir, "where the recording goes");
  app.add_flag("--keep", keep, "keep the recording");
  return run_cli("talus-record-bench", app, argc, argv, [&]() -> int {
    if (common.domain_id < 0 && !std::getenv("TALUS_DOMAIN_ID")) common.domain_id = 150 + getpid() % 60;
    const SystemConfig sys = load_system(common, "talus-record-bench");
    const std::string file = out_dir + "/talus-record-bench-" + std::to_string(getpid()) + ".mcap";
    const std::string log = file + ".log";
    const pid_t rec = fork();
    if (rec == 0) {
      const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      dup2(fd, 1);
      dup2(fd, 2);
      const std::string dom = std::to_string(sys.domain_id);
      execl(TALUS_BIN_DIR "/talus-record", "talus-record", "--output", file.c_str(), "--compression",
            compression.c_str(), "--domain", dom.c_str(), "--trial", "bench", static_cast<char*>(nullptr));
      _exit(127);
    }
    bus::Participant p(sys, "talus-record-bench");
    std::vector<std::unique_ptr<Publisher>> pubs;
    for (auto d : {msg::DEVICE_LEFT, msg::DEVICE_RIGHT}) {
      pubs.push_back(std::make_unique<TypedPublisher<msg::SensorSample>>(p, topics::sensor_sample(d), d, true));
      pubs.push_back(std::make_unique<TypedPublisher<msg::ActuatorCommand>>(p, topics::actuator_command(d), d, true));
      pubs.push_back(std::make_unique<TypedPublisher<msg::ControllerState>>(p, topics::controller_state(d), d, true));
    }
    pubs.push_back(
        std::make_unique<TypedPublisher<msg::SafetyStatus>>(p, topics::safety_status(), msg::DEVICE_LEFT, false));
    pubs.push_back(
        std::make_unique<TypedPublisher<msg::SafetyEvent>>(p, topics::safety_event(), msg::DEVICE_LEFT, false));
    pubs.push_back(
        std::make_unique<TypedPublisher<msg::OperatorRequest>>(p, topics::operator_request(), msg::DEVICE_LEFT, false));
    pubs.push_back(std::make_unique<TypedPublisher<msg::OperatorResponse>>(p, topics::operator_response(),
                                                                           msg::DEVICE_LEFT, false));
    pubs.push_back(std::make_unique<TypedPublisher<msg::Heartbeat>>(p, topics::heartbeat(), msg::DEVICE_LEFT, false));
    std::this_thread::sleep_for(std::chrono::seconds(3));  // discovery

    std::cout << "talus-record-bench: " << pubs.size() << " topics at " << rate << " Hz for " << duration
              << " s, compression " << compression << ", domain " << sys.domain_id << "\n";
    std::cout << "host: net.core.rmem_max " << bus::kernel_receive_buffer_max() << " B"
              << (p.receive_buffer_shortfall().empty() ? " (grants the profile's UDP receive buffer)\n"
                                                       : "\n  warning: " + p.receive_buffer_shortfall() + "\n");
    std::cout << "   t[s]  published   rss[MiB]  cpu[%]  file[MiB]\n";
    const int64_t period_ns = static_cast<int64_t>(1e9 / rate);
    const uint64_t total = static_cast<uint64_t>(duration * rate);
    PeriodicLoop loop(period_ns);
    uint64_t n = 0;
    const int64_t t0 = monotonic_ns();
    int64_t next_report = t0 + 10'000'000'000LL;
    double last_cpu = proc_stats(rec).cpu_s;
    int64_t last_t = t0;
    long max_rss = 0, rss_at_10s = 0;
    loop.run(
        [&] {
          // Every cycle is published: one this thread woke too late for is published now,
          // late, rather than skipped, so each topic gets exactly rate x duration samples.
          const uint64_t owed = std::min(total, static_cast<uint64_t>((monotonic_ns() - t0) / period_ns) + 1);
          while (n < owed) {
            ++n;
            for (auto& pb : pubs) pb->publish(n);
          }
          const int64_t now = monotonic_ns();
          if (now >= next_report) {
            const auto st = proc_stats(rec);
            max_rss = std::max(max_rss, st.rss_kib);
            if (!rss_at_10s) rss_at_10s = st.rss_kib;
            std::error_code ec;
            const auto size = std::filesystem::file_size(file, ec);
            std::printf("%7.0f  %9llu  %9.1f  %6.1f  %9.1f\n", (now - t0) * 1e-9, static_cast<unsigned long long>(n),
                        st.rss_kib / 1024.0, 100.0 * (st.cpu_s - last_cpu) / ((now - last_t) * 1e-9),
                        ec ? 0.0 : size / 1048576.0);
            std::fflush(stdout);
            last_cpu = st.cpu_s;
            last_t = now;
            next_report += 10'000'000'000LL;
          }
          return n < total;
        },
        [] { return !shutdown_requested(); });
    const double elapsed = (monotonic_ns() - t0) * 1e-9;
    const auto before_stop = proc_stats(rec);
    max_rss = std::max(max_rss, before_stop.rss_kib);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));  // let the last samples arrive
    kill(rec, SIGTERM);
    int status = 0;
    waitpid(rec, &status, 0);
    const int rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);

    mcap::McapReader r(file);
    std::map<std::string, std::string> end;
    for (const auto& m : r.metadata()) {
      if (m.name == "trial_end") end = std::map<std::string, std::string>(m.metadata.begin(), m.metadata.end());
    }
    uint64_t uncompressed = 0, compressed = 0;
    for (const auto& ci : r.chunk_indexes()) {
      uncompressed += ci.uncompressed_size;
      compressed += ci.compressed_size;
    }
    const double file_mib = r.file_size() / 1048576.0;
    std::cout << "\nresults (" << elapsed << " s of publishing, recorder exit code " << rc << ")\n";
    std::printf("  published            %llu samples per topic, %llu in all (%.0f samples/s)\n",
                static_cast<unsigned long long>(n), static_cast<unsigned long long>(n) * pubs.size(),
                n * pubs.size() / elapsed);
    std::printf(
        "  publisher            %.1f Hz per topic; woke late for %llu of %llu wake-ups (those cycles "
        "published late, none skipped)\n",
        n / elapsed, static_cast<unsigned long long>(loop.stats().overruns),
        static_cast<unsigned long long>(loop.stats().cycles));
    for (const auto& t : topics::all({msg::DEVICE_LEFT, msg::DEVICE_RIGHT})) {
      std::printf("  %-28s received %9s  dropped %6s  (rtps gaps %s)\n", t.name.c_str(),
                  end[t.name + ".received"].c_str(), end[t.name + ".dropped"].c_str(),
                  end[t.name + ".rtps_gaps"].c_str());
    }
    std::printf("  dropped in all       %s\n", end["samples_dropped"].c_str());
    std::printf("  recorder RSS         %.1f MiB after 10 s, %.1f MiB max, %.1f MiB at the end\n", rss_at_10s / 1024.0,
                max_rss / 1024.0, before_stop.rss_kib / 1024.0);
    std::printf("  recorder CPU         %.1f s (%.1f %% of one core)\n", before_stop.cpu_s,
                100.0 * before_stop.cpu_s / elapsed);
    std::printf("  file                 %.1f MiB, %.2f MiB/s; chunks %zu, uncompressed %.1f MiB, ratio %.2f\n",
                file_mib, file_mib / elapsed, r.chunk_indexes().size(), uncompressed / 1048576.0,
                compressed ? static_cast<double>(uncompressed) / compressed : 0.0);
    std::printf("  writer queue         max %s bytes pending, %s back-pressure waits\n",
                end["writer_max_pending_bytes"].c_str(), end["writer_backpressure_waits"].c_str());
    if (!keep) {
      std::filesystem::remove(file);
      std::filesystem::remove(log);
    } else {
      std::cout << "  kept " << file << "\n";
    }
    return 0;
  });
}
