#include "mcap_test_files.hpp"

#include "contract_samples.hpp"
#include "talus/mcap/contracts.hpp"
#include "talus/topics.hpp"
#include "talus/wire.hpp"

namespace talus::testing {

TestFile contract_file(mcap::Compression c, int rounds, std::size_t chunk_size) {
  TestFile f;
  mcap::WriterOptions o;
  o.compression = c;
  o.chunk_size = chunk_size;
  o.library = "talus tests";
  mcap::McapWriter w(std::make_unique<mcap::MemorySink>(f.bytes), o);
  namespace k = mcap::contracts;
  auto channel = [&](const std::string& type, const std::string& topic) {
    const uint16_t s = w.add_schema(type, k::kSchemaEncoding, k::find(type)->idl);
    return w.add_channel(s, topic, k::kMessageEncoding, {{"talus_qos_class", "test"}});
  };
  const uint16_t ss = channel("talus::msg::SensorSample", topics::sensor_sample(msg::DEVICE_LEFT).name);
  const uint16_t st = channel("talus::msg::SafetyStatus", topics::safety_status().name);
  const uint16_t cs = channel("talus::msg::ControllerState", topics::controller_state(msg::DEVICE_LEFT).name);
  const uint16_t hb = channel("talus::msg::Heartbeat", topics::heartbeat().name);
  const uint16_t ac = channel("talus::msg::ActuatorCommand", topics::actuator_command(msg::DEVICE_LEFT).name);
  const uint16_t ev = channel("talus::msg::SafetyEvent", topics::safety_event().name);
  const uint16_t rq = channel("talus::msg::OperatorRequest", topics::operator_request().name);
  const uint16_t rs = channel("talus::msg::OperatorResponse", topics::operator_response().name);
  w.write_metadata({"trial", {{"subject_id", "S-test"}}});
  auto put = [&](uint16_t ch, const auto& m, uint64_t n) {
    const auto b = wire::serialize(m);
    w.write(ch, static_cast<uint32_t>(n), 1'000'000'000ull * 1000 + n * 1000, 1'000'000'000ull * 1000 + n * 1000 - 7,
            b.data(), b.size());
    ++f.messages;
  };
  for (int n = 1; n <= rounds; ++n) {
    msg::SensorSample a;
    fill(a, n);
    put(ss, a, n);
    msg::SafetyStatus b;
    fill(b, n);
    put(st, b, n);
    msg::ControllerState c2;
    fill(c2, n);
    put(cs, c2, n);
    msg::Heartbeat d;
    fill(d, n);
    put(hb, d, n);
    msg::ActuatorCommand e;
    fill(e, n);
    put(ac, e, n);
    msg::SafetyEvent g;
    fill(g, n);
    put(ev, g, n);
    msg::OperatorRequest h;
    fill(h, n);
    put(rq, h, n);
    msg::OperatorResponse i;
    fill(i, n);
    put(rs, i, n);
  }
  w.write_metadata({"trial_end", {{"complete", "true"}}});
  w.close();
  return f;
}

}  // namespace talus::testing
