// LawRequests: a SELECT_LAW request takes effect only with the supervisor's acceptance of that very
// request (request_id and origin), in either order of arrival; a refusal, an answer to another
// request, or one that comes too late changes nothing.
#include <gtest/gtest.h>

#include <string>

#include "law_requests.hpp"

using talus::controller::LawRequests;
namespace msg = talus::msg;

namespace {
constexpr int64_t kS = 1'000'000'000;
}

TEST(LawRequests, TheRequestAloneChangesNothing) {
  LawRequests l;
  EXPECT_FALSE(l.on_request(1, "cli@host", msg::LAW_PID, 0));
  EXPECT_EQ(l.held_requests(), 1u);
}

TEST(LawRequests, AcceptedAfterTheRequestSelectsTheRequestedLaw) {
  LawRequests l;
  EXPECT_FALSE(l.on_request(7, "dashboard@lab", msg::LAW_PID, 0));
  const auto law = l.on_response(7, "dashboard@lab", true, kS / 10);
  ASSERT_TRUE(law);
  EXPECT_EQ(*law, msg::LAW_PID);
  EXPECT_EQ(l.held_requests(), 0u);
  EXPECT_FALSE(l.on_response(7, "dashboard@lab", true, kS / 5)) << "the same answer again applies nothing twice";
}

TEST(LawRequests, AnAnswerBeforeItsRequestIsHeldUntilTheRequestArrives) {
  LawRequests l;
  EXPECT_FALSE(l.on_response(3, "cli@a", true, 0));
  EXPECT_EQ(l.held_answers(), 1u);
  const auto law = l.on_request(3, "cli@a", msg::LAW_ADAPTIVE_BACKSTEPPING, kS / 100);
  ASSERT_TRUE(law);
  EXPECT_EQ(*law, msg::LAW_ADAPTIVE_BACKSTEPPING);
}

TEST(LawRequests, ARefusalOrAnotherRequestsAnswerChangesNothing) {
  LawRequests l;
  l.on_request(1, "cli@a", msg::LAW_PID, 0);
  EXPECT_FALSE(l.on_response(1, "cli@a", false, 1)) << "refused";
  EXPECT_FALSE(l.on_response(1, "cli@a", true, 2)) << "the refused request is gone";
  l.on_request(2, "cli@a", msg::LAW_PID, 3);
  EXPECT_FALSE(l.on_response(2, "cli@b", true, 4)) << "same id, another origin";
  EXPECT_FALSE(l.on_response(9, "cli@a", true, 5)) << "another id";
  EXPECT_FALSE(l.on_response(0, "cli@a", false, 6));
  EXPECT_FALSE(l.on_request(0, "cli@a", msg::LAW_PID, 7)) << "refused before its request arrived";
}

TEST(LawRequests, HeldItemsExpireAndCapacityKeepsTheNewest) {
  LawRequests l;
  l.on_request(1, "cli@a", msg::LAW_PID, 0);
  EXPECT_FALSE(l.on_response(1, "cli@a", true, LawRequests::kHoldNs + 1)) << "too late: no longer held";
  for (uint64_t i = 0; i < LawRequests::kCapacity + 3; ++i)
    l.on_request(100 + i, "cli@a", msg::LAW_PID, 10 * kS + static_cast<int64_t>(i));
  EXPECT_EQ(l.held_requests(), LawRequests::kCapacity);
  EXPECT_FALSE(l.on_response(100, "cli@a", true, 10 * kS + 20)) << "the oldest was dropped";
  EXPECT_TRUE(l.on_response(100 + LawRequests::kCapacity + 2, "cli@a", true, 10 * kS + 21)) << "the newest is held";
}

TEST(LawRequests, AnOriginLongerThanTheContractCarriesIsNoRequest) {
  LawRequests l;
  const std::string long_origin(LawRequests::kOriginChars + 1, 'x');
  EXPECT_FALSE(l.on_request(1, long_origin, msg::LAW_PID, 0));
  EXPECT_FALSE(l.on_response(1, long_origin, true, 1));
  EXPECT_EQ(l.held_requests() + l.held_answers(), 0u);
}
