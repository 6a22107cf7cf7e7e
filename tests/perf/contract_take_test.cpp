// Taking a contract sample allocates nothing: the bounded strings of the generated CDR code
// are read straight into their FixedString (talus/msg/fixed_string_cdr.hpp), with the same
// result fastcdr's std::string overload gave (text up to the NUL, cut at the bound), and a
// length past the payload is refused, not read. SafetyStatus is the type the bridge and the
// controller take at 200 Hz, with the longest strings.
#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <vector>

#include "SafetyStatusPubSubTypes.h"
#include "alloc_counter.hpp"

using namespace talus;
using eprosima::fastrtps::rtps::SerializedPayload_t;

namespace {

msg::Trip trip(int i, std::size_t detail_chars) {
  msg::Trip t;
  t.reason(msg::TRIP_ANKLE_ANGLE);
  t.device_id(msg::DEVICE_LEFT);
  t.value(0.3 + i);
  t.limit(0.26);
  t.time_ns(1'700'000'000'000'000'000LL + i);
  t.sample_sequence_number(1000u + static_cast<uint64_t>(i));
  t.detail(std::string(detail_chars, static_cast<char>('a' + i)));
  return t;
}

// A verdict with every string at its bound and `trips` trips in each list.
msg::SafetyStatus full_status(int trips) {
  msg::SafetyStatus s;
  s.sequence_number(42);
  s.state(msg::SAFETY_STATE_TRIPPED);
  for (int i = 0; i < trips; ++i) {
    s.active_trips().push_back(trip(i, 96));
    s.latched_trips().push_back(trip(i + 1, 95));
  }
  s.armed_by(std::string(64, 'o'));
  s.state_reason(std::string(128, 'r'));
  return s;
}

// SerializedPayload_t owns its buffer but copies shallowly: held by pointer.
using Payload = std::unique_ptr<SerializedPayload_t>;

template <class PubSub, class T>
Payload payload_of(T& value) {
  PubSub type;
  auto p = std::make_unique<SerializedPayload_t>(type.getSerializedSizeProvider(&value)());
  EXPECT_TRUE(type.serialize(&value, p.get()));
  return p;
}

// The CDR bytes of a SafetyEvent whose operator_id carries `operator_id` as written (any
// length), followed by reason "ok": what a peer that ignores the bound would send.
Payload event_with_operator_id(const std::string& operator_id, uint32_t length_field) {
  auto p = std::make_unique<SerializedPayload_t>(1024);
  eprosima::fastcdr::FastBuffer buf(reinterpret_cast<char*>(p->data), p->max_size);
  eprosima::fastcdr::Cdr cdr(buf, eprosima::fastcdr::Cdr::DEFAULT_ENDIAN, eprosima::fastcdr::Cdr::DDS_CDR);
  cdr.serialize_encapsulation();
  msg::SafetyEvent e;
  e.cause(trip(0, 3));
  cdr << e.sequence_number() << e.time_ns() << static_cast<uint32_t>(e.from_state())
      << static_cast<uint32_t>(e.to_state());
  e.cause().serialize(cdr);
  cdr << length_field;
  cdr.serializeArray(operator_id.data(), operator_id.size());
  cdr << '\0';
  cdr << "ok";
  p->length = static_cast<uint32_t>(cdr.getSerializedDataLength());
  return p;
}

}  // namespace

TEST(BoundedStringCdr, ReadsBackEveryStringAtItsBoundAndEmpty) {
  for (int trips : {0, 1, 16}) {
    msg::SafetyStatus sent = full_status(trips);
    Payload p = payload_of<msg::SafetyStatusPubSubType>(sent);
    msg::SafetyStatus got;
    ASSERT_TRUE(msg::SafetyStatusPubSubType().deserialize(p.get(), &got));
    EXPECT_EQ(got, sent) << trips << " trips";
    EXPECT_EQ(got.state_reason().size(), 128u);
    EXPECT_EQ(got.active_trips().size(), static_cast<std::size_t>(trips));
  }
  msg::SafetyStatus empty;
  Payload p = payload_of<msg::SafetyStatusPubSubType>(empty);
  msg::SafetyStatus got = full_status(2);  // a previous sample's text must not survive
  ASSERT_TRUE(msg::SafetyStatusPubSubType().deserialize(p.get(), &got));
  EXPECT_EQ(got, empty);
  EXPECT_EQ(got.state_reason().size(), 0u);
}

TEST(BoundedStringCdr, CutsAnOverlongWireStringAtTheBoundAndReadsOnAfterIt) {
  const std::string long_id(100, 'x');  // operator_id is string<64>
  Payload p = event_with_operator_id(long_id, static_cast<uint32_t>(long_id.size() + 1));
  msg::SafetyEvent got;
  ASSERT_TRUE(msg::SafetyEventPubSubType().deserialize(p.get(), &got));
  EXPECT_EQ(got.operator_id().to_string(), std::string(64, 'x'));
  EXPECT_EQ(got.reason().to_string(), "ok") << "the rest of the overlong string must be skipped";
}

TEST(BoundedStringCdr, RefusesALengthThatRunsPastThePayload) {
  for (uint32_t length : {200u, 0x7fffffffu}) {
    Payload p = event_with_operator_id("abc", length);
    msg::SafetyEvent got;
    EXPECT_FALSE(msg::SafetyEventPubSubType().deserialize(p.get(), &got)) << length;
  }
}

TEST(OneKilohertzPath, TakingASafetyStatusAllocatesNothing) {
  std::vector<Payload> payloads;
  for (int trips : {0, 3, 16, 1}) {
    msg::SafetyStatus s = full_status(trips);
    payloads.push_back(payload_of<msg::SafetyStatusPubSubType>(s));
  }
  msg::SafetyStatusPubSubType type;
  msg::SafetyStatus taken;  // as a reader takes into its own sample: the trip lists grow once
  for (auto& p : payloads) ASSERT_TRUE(type.deserialize(p.get(), &taken));
  talus::test::CountingAllocations c;
  for (int k = 0; k < 1000; ++k) {
    if (!type.deserialize(payloads[static_cast<std::size_t>(k) % payloads.size()].get(), &taken)) break;
  }
  const uint64_t n = c.news();
  EXPECT_EQ(taken.latched_trips().size(), 1u);
  EXPECT_EQ(n, 0u) << "heap allocations in 1000 SafetyStatus deserializations";
}
