// The monitor's clock made of stamps (StampClock), with fabricated stamps: one
// sender's wild stamps never move it, a whole team heard again after a gap does.
#include <gtest/gtest.h>

#include <stdexcept>

#include "continuum/stamp_clock.hpp"

namespace continuum {
namespace {

constexpr double kMaxFuture_s = 0.5;

TEST(StampClock, TrustedTimesAdvanceItAndNeverBack) {
  StampClock c(5);
  EXPECT_FALSE(c.now_s().has_value());
  // Nothing to jump from before the first trusted time.
  EXPECT_FALSE(c.future_stamp(1, 9.0, kMaxFuture_s));
  c.advance(1.0);
  c.advance(0.5);
  EXPECT_DOUBLE_EQ(*c.now_s(), 1.0);
  c.advance(1.2);
  EXPECT_DOUBLE_EQ(*c.now_s(), 1.2);
  c.reset();
  EXPECT_FALSE(c.now_s().has_value());
  EXPECT_THROW(StampClock(0), std::invalid_argument);
}

TEST(StampClock, OneSendersWildStampsNeverMoveIt) {
  StampClock c(5);
  c.advance(10.0);
  // Agent 3 stamps 100 s ahead, consistently, for a second of states.
  for (int k = 0; k < 60; ++k) {
    EXPECT_FALSE(c.future_stamp(3, 110.0 + k / 60.0, kMaxFuture_s)) << k;
    c.advance(10.0 + k / 60.0);  // the others' states go on being accepted
  }
  EXPECT_EQ(c.jumps(), 0u);
  EXPECT_NEAR(*c.now_s(), 10.0 + 59.0 / 60.0, 1e-12);
}

TEST(StampClock, TheTeamHeardAgainAfterAGapMovesItToTheOldestAgreeingStamp) {
  StampClock c(5);
  c.advance(10.0);
  // Two seconds of nothing, then states from 4 and 5 (2 of them from 4).
  EXPECT_FALSE(c.future_stamp(4, 12.00, kMaxFuture_s));
  EXPECT_FALSE(c.future_stamp(4, 12.02, kMaxFuture_s));  // one sender: not enough
  EXPECT_TRUE(c.future_stamp(5, 12.01, kMaxFuture_s));
  EXPECT_DOUBLE_EQ(*c.now_s(), 12.00);
  EXPECT_EQ(c.jumps(), 1u);
  EXPECT_DOUBLE_EQ(c.largest_jump_s(), 2.0);
}

TEST(StampClock, OnlyAgreeingStampsConfirmAJump) {
  StampClock c(5);
  c.advance(10.0);
  // Two wild senders that disagree with each other (40 s apart) and a third.
  EXPECT_FALSE(c.future_stamp(2, 50.0, kMaxFuture_s));
  EXPECT_FALSE(c.future_stamp(3, 90.0, kMaxFuture_s));
  EXPECT_FALSE(c.future_stamp(2, 50.1, kMaxFuture_s));
  EXPECT_FALSE(c.future_stamp(4, 130.0, kMaxFuture_s));
  EXPECT_EQ(c.jumps(), 0u);
  // Stamps the clock has since passed confirm nothing.
  StampClock d(5);
  d.advance(10.0);
  EXPECT_FALSE(d.future_stamp(1, 11.0, kMaxFuture_s));
  EXPECT_FALSE(d.future_stamp(2, 11.0, kMaxFuture_s));
  d.advance(11.2);
  EXPECT_FALSE(d.future_stamp(3, 11.8, kMaxFuture_s));
  EXPECT_DOUBLE_EQ(*d.now_s(), 11.2);
}

TEST(StampClock, AOneVehicleTeamJumpsOnThreeAgreeingStampsOfItsOneSender) {
  StampClock c(1);
  c.advance(10.0);
  EXPECT_FALSE(c.future_stamp(1, 500.0, kMaxFuture_s));  // one wild stamp...
  c.advance(10.02);                                      // ...then the genuine stream
  EXPECT_FALSE(c.future_stamp(1, 13.00, kMaxFuture_s));  // a gap
  EXPECT_FALSE(c.future_stamp(1, 13.02, kMaxFuture_s));
  EXPECT_TRUE(c.future_stamp(1, 13.03, kMaxFuture_s));
  EXPECT_DOUBLE_EQ(*c.now_s(), 13.00);
}

}  // namespace
}  // namespace continuum
