#include "talus/child_process.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <thread>

namespace talus {

ChildProcess::ChildProcess(std::vector<std::string> argv, const std::map<std::string, std::string>& env,
                           const std::string& log_path) {
  int fd;
  if (log_path.empty()) {
    char tmpl[] = "/tmp/talus-child-XXXXXX";
    fd = mkstemp(tmpl);
    log_path_ = tmpl;
    temp_log_ = true;
  } else {
    log_path_ = log_path;
    fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  }
  if (fd < 0) throw std::runtime_error("cannot open log file " + log_path_ + ": " + std::strerror(errno));
  const pid_t parent = getpid();
  pid_ = fork();
  if (pid_ < 0) throw std::runtime_error("fork failed");
  if (pid_ == 0) {
    // Never outlive the parent: a launcher (or test) killed with SIGKILL leaves no bridge or
    // controller running on its own. SIGTERM lets the child stop cleanly (the bridge zeroes
    // its output). The signal follows the forking *thread*: ChildProcess lives in the thread
    // that supervises it. If the parent is already gone, stop now.
    prctl(PR_SET_PDEATHSIG, SIGTERM);
    if (getppid() != parent) _exit(0);
    dup2(fd, STDOUT_FILENO);
    dup2(fd, STDERR_FILENO);
    // Nothing else of the parent's: without this a started process held the launcher's DDS
    // sockets and its shared-memory port locks (Fast DDS opens them without O_CLOEXEC).
    ::close_range(3, ~0U, 0);
    setpgid(0, 0);
    for (const auto& [k, v] : env) setenv(k.c_str(), v.c_str(), 1);
    std::vector<char*> args;
    args.reserve(argv.size() + 1);
    for (auto& a : argv) args.push_back(a.data());
    args.push_back(nullptr);
    execv(args[0], args.data());
    dprintf(STDERR_FILENO, "cannot start %s: %s\n", args[0], std::strerror(errno));
    _exit(127);
  }
  close(fd);
}

ChildProcess::~ChildProcess() {
  if (running()) {
    ::kill(pid_, SIGKILL);
    wait(std::chrono::milliseconds(5000));
  }
  if (temp_log_) unlink(log_path_.c_str());
}

bool ChildProcess::running() {
  if (exited_ || pid_ <= 0) return false;
  int st = 0;
  const pid_t r = waitpid(pid_, &st, WNOHANG);
  if (r == pid_) {
    exited_ = true;
    status_code_ = WIFEXITED(st) ? WEXITSTATUS(st) : 128 + WTERMSIG(st);
    return false;
  }
  return true;
}

void ChildProcess::signal(int sig) {
  if (running()) ::kill(pid_, sig);
}

int ChildProcess::wait(std::chrono::milliseconds timeout) {
  const auto end = std::chrono::steady_clock::now() + timeout;
  while (running()) {
    if (std::chrono::steady_clock::now() >= end) return -1;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return status_code_;
}

int ChildProcess::stop(std::chrono::milliseconds grace) {
  if (!running()) return status_code_;
  if (pid_ > 0) ::kill(pid_, SIGCONT);  // a stopped child cannot handle SIGTERM
  signal(SIGTERM);
  int rc = wait(grace);
  if (rc == -1) {
    signal(SIGKILL);
    rc = wait(std::chrono::milliseconds(5000));
  }
  return rc;
}

std::string ChildProcess::output() const {
  std::ifstream in(log_path_);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace talus
