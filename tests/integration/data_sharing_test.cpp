// The 1 kHz contracts reach their same-host consumers by Fast DDS data-sharing, as
// config/fastdds_profiles.xml asks (data_sharing AUTOMATIC on sensor / command). Fast DDS
// silently falls back to the transports when it thinks a type unbounded, as fastddsgen 2.3 says
// of every struct with an enum member; a data-sharing writer shows as its pool in /dev/shm.
#include <gtest/gtest.h>

#include <dirent.h>
#include <fmt/format.h>

#include <string>
#include <thread>

#include "child_process.hpp"
#include "talus/bus.hpp"
#include "talus/system_config.hpp"
#include "talus/topics.hpp"

using namespace talus;
using namespace std::chrono_literals;

namespace {

// /dev/shm/fast_datasharing_<guid prefix>_<entity id>: the writer's shared history pool.
bool has_data_sharing_pool(const bus::WriterBase& w) {
  std::string prefix = "fast_datasharing_";
  const WriterId id = w.id();
  for (std::size_t i = 0; i < 12; ++i) prefix += fmt::format("{}{:02x}", i ? "." : "", id.bytes[i]);
  prefix += "_";
  DIR* d = opendir("/dev/shm");
  if (!d) return false;
  bool found = false;
  while (const dirent* e = readdir(d)) found = found || std::string(e->d_name).rfind(prefix, 0) == 0;
  closedir(d);
  return found;
}

template <typename T>
void expect_delivered_by_data_sharing(const Topic<T>& topic, const char* what) {
  const SystemConfig sys =
      load_system_config(std::string(TALUS_SOURCE_DIR) + "/config/talus.yaml", talus::testing::unique_domain_id());
  bus::Participant pub(sys, "data-sharing-writer");
  bus::Participant sub(sys, "data-sharing-reader");
  auto writer = pub.writer(topic);
  auto reader = sub.reader(topic);
  for (int i = 0; i < 500 && reader->status().matched.load() == 0; ++i) std::this_thread::sleep_for(10ms);
  ASSERT_GT(reader->status().matched.load(), 0) << what << ": no match";
  EXPECT_TRUE(has_data_sharing_pool(*writer)) << what << ": the writer has no data-sharing pool in /dev/shm";
  T sent;
  sent.sequence_number(42);
  ASSERT_TRUE(writer->write(sent));
  ASSERT_TRUE(reader->wait(2s)) << what;
  T got;
  ASSERT_TRUE(reader->take(got)) << what;
  EXPECT_EQ(got.sequence_number(), 42u) << what;
}

}  // namespace

TEST(DataSharing, SensorSampleReachesItsConsumerFromTheWritersPool) {
  expect_delivered_by_data_sharing(topics::sensor_sample(msg::DEVICE_LEFT), "sensor_sample");
}

TEST(DataSharing, ActuatorCommandReachesItsConsumerFromTheWritersPool) {
  expect_delivered_by_data_sharing(topics::actuator_command(msg::DEVICE_LEFT), "actuator_command");
}
