// StateSync: the lockstep inputs of one agent, with fabricated ticks and wall
// times.
#include "continuum/agent/state_sync.hpp"

#include <gtest/gtest.h>

using continuum::agent::StateSync;

namespace {

Eigen::VectorXd at(double x) { return Eigen::Vector2d(x, 0.0); }

std::vector<std::uint64_t> ticks_of(const std::vector<StateSync::Heard>& h, int id) {
  std::vector<std::uint64_t> out;
  for (const auto& s : h)
    if (s.id == id) out.push_back(s.tick);
  return out;
}

}  // namespace

TEST(StateSync, NothingAwaitedIsAlwaysReady) {
  StateSync s(1.5);
  EXPECT_TRUE(s.ready(0, 0.0));
  EXPECT_TRUE(s.ready(1000, 0.0));
  EXPECT_TRUE(s.give_up(1000).empty());
}

TEST(StateSync, ReadyOnlyOnceEveryAwaitedTeammateSentTheTick) {
  StateSync s(1.5);
  s.await(2);
  s.await(3);
  EXPECT_FALSE(s.ready(0, 0.0));  // nothing heard yet
  s.heard(2, 6, 0.015, at(1.0));
  EXPECT_FALSE(s.ready(6, 0.0));
  s.heard(3, 6, 0.015, at(2.0));
  EXPECT_TRUE(s.ready(6, 0.0));
  EXPECT_FALSE(s.ready(13, 0.0));
  s.heard(3, 13, 0.0325, at(2.0));  // a later tick also answers an earlier wait
  EXPECT_TRUE(s.ready(6, 0.0));
  EXPECT_FALSE(s.ready(13, 0.0));
}

TEST(StateSync, ReleaseHandsOnByTickInArrivalOrder) {
  StateSync s(1.5);
  s.await(2);
  s.heard(2, 6, 0.015, at(1.0));
  s.heard(2, 13, 0.0325, at(1.1));  // arrived before this agent reached tick 13
  s.heard(4, 6, 0.015, at(4.0));    // not awaited: handed on, never waited for
  const auto first = s.release(6);
  EXPECT_EQ(ticks_of(first, 2), (std::vector<std::uint64_t>{6}));
  EXPECT_EQ(ticks_of(first, 4), (std::vector<std::uint64_t>{6}));
  EXPECT_TRUE(s.release(12).empty());
  const auto second = s.release(13);
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].tick, 13u);
  EXPECT_DOUBLE_EQ(second[0].stamp_s, 0.0325);
  EXPECT_DOUBLE_EQ(second[0].position_m.x(), 1.1);
  s.heard(2, 20, 0.05, at(1.2));
  s.heard(2, 26, 0.065, at(1.3));
  EXPECT_EQ(ticks_of(s.release(std::nullopt), 2), (std::vector<std::uint64_t>{20, 26}));
}

TEST(StateSync, GivingUpTakesTheMissingForDeadUntilHeardAgain) {
  StateSync s(1.5);
  s.await(2);
  s.await(3);
  s.heard(2, 6, 0.015, at(1.0));
  EXPECT_FALSE(s.ready(6, 0.0));
  EXPECT_EQ(s.give_up(6), (std::vector<int>{3}));
  EXPECT_TRUE(s.dead(3));
  EXPECT_TRUE(s.ready(6, 0.0));    // not waited for again ...
  EXPECT_FALSE(s.ready(13, 0.0));  // ... while the live one still is
  s.heard(2, 13, 0.0325, at(1.0));
  EXPECT_TRUE(s.ready(13, 0.0));
  s.heard(3, 20, 0.05, at(2.0));  // heard again: awaited again
  EXPECT_FALSE(s.dead(3));
  EXPECT_FALSE(s.ready(26, 0.0));
}

TEST(StateSync, ALostTokenTakesItsTeammateForDeadOnlyOnceConfirmed) {
  StateSync s(1.5);
  s.await(3);
  s.token_lost(3, 10.0);
  s.token_lost(3, 10.9);  // a second report keeps the first time
  EXPECT_FALSE(s.ready(6, 11.4));
  EXPECT_FALSE(s.dead(3));
  EXPECT_TRUE(s.ready(6, 11.5));
  EXPECT_TRUE(s.dead(3));
  s.token_regained(3);
  EXPECT_FALSE(s.dead(3));
  EXPECT_FALSE(s.ready(6, 20.0));
  s.token_lost(3, 30.0);
  s.heard(3, 6, 0.015, at(2.0));  // a state clears a lost token too
  EXPECT_TRUE(s.ready(6, 40.0));
  EXPECT_FALSE(s.ready(13, 40.0));
}
