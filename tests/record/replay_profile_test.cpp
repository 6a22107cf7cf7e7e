// The "*.replay" writer profiles of config/fastdds_profiles.xml (talus-replay's writers) are the
// class's "*.writer" profile with exactly two changes: KEEP_ALL history and a 20 ms reliable
// heartbeat period (what talus-replay set in code before the QoS moved to the XML).
#include <gtest/gtest.h>

#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/publisher/qos/DataWriterQos.hpp>

#include "child_process.hpp"
#include "talus/bus.hpp"
#include "talus/system_config.hpp"
#include "talus/topics.hpp"

using namespace talus;
namespace fdds = eprosima::fastdds::dds;
using eprosima::fastrtps::types::ReturnCode_t;

TEST(ReplayProfiles, AreTheWriterProfilesKeepingEverySample) {
  const SystemConfig sys =
      load_system_config(std::string(TALUS_SOURCE_DIR) + "/config/talus.yaml", talus::testing::unique_domain_id());
  bus::Participant p(sys, "replay-profile-test");
  for (QosClass c : {QosClass::Sensor, QosClass::Command, QosClass::State, QosClass::Safety, QosClass::Event,
                     QosClass::Operator, QosClass::Heartbeat}) {
    const std::string cls = qos_class_name(c);
    fdds::DataWriterQos writer, replay;
    ASSERT_EQ(p.publisher()->get_datawriter_qos_from_profile(cls + ".writer", writer), ReturnCode_t::RETCODE_OK) << cls;
    ASSERT_EQ(p.publisher()->get_datawriter_qos_from_profile(cls + ".replay", replay), ReturnCode_t::RETCODE_OK) << cls;
    EXPECT_EQ(replay.history().kind, fdds::KEEP_ALL_HISTORY_QOS) << cls;
    EXPECT_EQ(replay.reliable_writer_qos().times.heartbeatPeriod, eprosima::fastrtps::Duration_t(0, 20'000'000)) << cls;
    // Everything else as the class's writer.
    replay.history().kind = writer.history().kind;
    replay.reliable_writer_qos().times.heartbeatPeriod = writer.reliable_writer_qos().times.heartbeatPeriod;
    EXPECT_TRUE(replay == writer) << cls << ".replay differs from " << cls << ".writer beyond history and heartbeat";
  }
}
