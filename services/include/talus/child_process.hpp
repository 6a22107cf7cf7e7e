#pragma once
// Starts and supervises child processes (the launcher, tests): fork/exec in its own process
// group, signals, wait with timeout, output captured to a file. A child never outlives its
// parent: it gets SIGTERM when the thread that started it ends (PR_SET_PDEATHSIG), also when
// the parent is killed with SIGKILL.
#include <sys/types.h>

#include <chrono>
#include <map>
#include <string>
#include <vector>

namespace talus {

class ChildProcess {
 public:
  // Starts argv[0] with `env` added to the environment. stdout+stderr go to `log_path`, or to
  // a temporary file (removed on destruction) when empty.
  ChildProcess(std::vector<std::string> argv, const std::map<std::string, std::string>& env = {},
               const std::string& log_path = {});
  ~ChildProcess();  // SIGKILLs a child that is still running
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  bool running();
  void signal(int sig);
  // Waits for exit; the exit code (128+signal if killed), or -1 on timeout.
  int wait(std::chrono::milliseconds timeout);
  // SIGTERM, then SIGKILL after `grace`; returns the exit code.
  int stop(std::chrono::milliseconds grace = std::chrono::milliseconds(3000));
  // Exit code once it has exited, else -1.
  int exit_code() const { return exited_ ? status_code_ : -1; }
  std::string output() const;
  const std::string& log_path() const { return log_path_; }

 private:
  pid_t pid_ = -1;
  int status_code_ = -1;
  bool exited_ = false;
  bool temp_log_ = false;
  std::string log_path_;
};

}  // namespace talus
