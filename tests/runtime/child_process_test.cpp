// A started process inherits stdout and stderr from ChildProcess, and no other descriptor of
// its parent (the launcher's DDS sockets and shared-memory port locks stay the launcher's).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <string>

#include "talus/child_process.hpp"

TEST(ChildProcess, InheritsNoDescriptorButItsOutput) {
  const int fd = ::open("/dev/null", O_RDONLY);  // no O_CLOEXEC: exec alone would pass it on
  ASSERT_GE(fd, 3);
  const std::string probe = "test -e /proc/self/fd/" + std::to_string(fd) + " && echo inherited || echo closed";
  talus::ChildProcess child({"/bin/sh", "-c", probe});
  EXPECT_EQ(child.wait(std::chrono::seconds(10)), 0);
  ::close(fd);
  EXPECT_EQ(child.output(), "closed\n");
}
