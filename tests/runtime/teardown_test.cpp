// exit_if_teardown_hangs: a process whose work is done exits with its code even when what is
// left of its shutdown hangs (a stuck DDS teardown), and says so; one that ends normally is
// not touched.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

#include "talus/process.hpp"

namespace {

int run_child(bool hang) {
  const pid_t pid = fork();
  if (pid == 0) {
    talus::exit_if_teardown_hangs("teardown-test", 3, std::chrono::milliseconds(200));
    if (hang) std::this_thread::sleep_for(std::chrono::seconds(60));  // the "teardown" never ends
    std::_Exit(0);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace

TEST(TeardownWatchdog, AHangingShutdownExitsWithTheWorksCode) { EXPECT_EQ(run_child(true), 3); }

TEST(TeardownWatchdog, AShutdownThatEndsIsNotTouched) { EXPECT_EQ(run_child(false), 0); }
