#include <gtest/gtest.h>

#include "talus/bus.hpp"

using talus::bus::udp_receive_buffer_shortfall;

TEST(ReceiveBufferShortfall, NamesTheSysctlWhenTheKernelCapsTheProfilesBuffer) {
  const std::string w = udp_receive_buffer_shortfall("profiles.xml", 4194304, 212992);
  EXPECT_NE(w.find("profiles.xml"), std::string::npos) << w;
  EXPECT_NE(w.find("212992"), std::string::npos) << w;
  EXPECT_NE(w.find("sudo sysctl -w net.core.rmem_max=4194304"), std::string::npos) << w;
}

TEST(ReceiveBufferShortfall, SilentWhenGrantedOrUnknown) {
  EXPECT_EQ(udp_receive_buffer_shortfall("p.xml", 4194304, 4194304), "");
  EXPECT_EQ(udp_receive_buffer_shortfall("p.xml", 4194304, 8388608), "");
  EXPECT_EQ(udp_receive_buffer_shortfall("p.xml", 0, 212992), "");   // the profile asks for nothing
  EXPECT_EQ(udp_receive_buffer_shortfall("p.xml", 4194304, 0), "");  // /proc unreadable
}
