#include "child_process.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <random>

namespace talus::testing {

std::string bin(const std::string& name) { return std::string(TALUS_BIN_DIR) + "/" + name; }

int unique_domain_id() {
  // ctest runs several test processes at once. Each claims a domain in 100..229 by holding an
  // exclusive lock on /tmp/talus-domain-<id>.lock for its lifetime (the fd is never closed),
  // so two tests on this machine never share a domain.
  std::random_device rd;
  const int start = static_cast<int>(rd() % 130);
  for (int i = 0; i < 130; ++i) {
    const int id = 100 + (start + i) % 130;
    const std::string path = "/tmp/talus-domain-" + std::to_string(id) + ".lock";
    const int fd = ::open(path.c_str(), O_CREAT | O_RDWR | O_CLOEXEC, 0666);
    if (fd < 0) continue;
    if (::flock(fd, LOCK_EX | LOCK_NB) == 0) return id;
    ::close(fd);
  }
  return 100 + start;  // all taken: fall back to a random one
}

std::map<std::string, std::string> test_env(int domain) {
  // TALUS_REALTIME=off: ctest runs several whole systems at once on two cores; SCHED_FIFO is
  // for one system on its machine (the shipped `auto`, measured by ./talus bench).
  return {{"TALUS_DOMAIN_ID", std::to_string(domain)},
          {"TALUS_CONFIG_DIR", std::string(TALUS_SOURCE_DIR) + "/config"},
          {"TALUS_REALTIME", "off"}};
}

}  // namespace talus::testing
