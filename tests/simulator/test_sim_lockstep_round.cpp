// The simulator's exchange round (LockstepRound), with fabricated wall times:
// when it waits, re-sends, gives up, goes on without a lost agent, what counts
// as an answer, a token loss or a missed deadline, and when the flight is done.
#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

#include "continuum/sim/lockstep_round.hpp"

namespace continuum::sim {
namespace {

using Step = LockstepRound::Step;
constexpr double kPeriod = LockstepRound::kResendPeriod_s;
constexpr double kT0 = 100.0;  // wall time the flight starts and tick 0's frames go out

// Default faults: a 0.5 s lease, an agent taken for hung after 4 s.
HealthLimits limits(TimeMode mode) { return health_limits(FaultParams{}, mode); }

// A flight of n vehicles whose first round (tick 0) went out at kT0.
// timeout_s below the hung limit: the round gives up before anyone is taken for hung.
LockstepRound flying(std::size_t n, double timeout_s = 2.0, TimeMode mode = TimeMode::kLockstep) {
  LockstepRound r(n, mode, limits(mode), timeout_s);
  r.start(kT0);
  r.begin(0);
  r.sent(kT0);
  return r;
}

TEST(LockstepRound, AdvancesOnceEveryLiveVehicleAnswered) {
  LockstepRound r = flying(2);
  EXPECT_TRUE(r.answer(0, 0, false, kT0 + 0.01));
  EXPECT_NE(r.look(kT0 + 0.02).step, Step::kAdvance);
  EXPECT_TRUE(r.answer(1, 0, false, kT0 + 0.03));
  EXPECT_EQ(r.look(kT0 + 0.03).step, Step::kAdvance);
}

TEST(LockstepRound, ADuplicateAnswerDoesNotCount) {
  LockstepRound r = flying(2);
  EXPECT_TRUE(r.answer(0, 0, false, kT0 + 0.01));
  EXPECT_FALSE(r.answer(0, 0, false, kT0 + 0.02));  // the answer to a re-sent frame
  EXPECT_NE(r.look(kT0 + 0.03).step, Step::kAdvance);
}

TEST(LockstepRound, AnAnswerForAnotherTickDoesNotCount) {
  LockstepRound r = flying(1);
  r.begin(7);
  r.sent(kT0 + 1.0);
  EXPECT_FALSE(r.answer(0, 6, false, kT0 + 1.01));
  EXPECT_FALSE(r.answer(0, 8, false, kT0 + 1.01));
  EXPECT_TRUE(r.answer(0, 7, false, kT0 + 1.02));
}

TEST(LockstepRound, WaitsForTheResendPeriodAfterTheFramesWentOut) {
  LockstepRound r = flying(2);
  const LockstepRound::Decision d = r.look(kT0 + 0.5 * kPeriod);
  EXPECT_EQ(d.step, Step::kWait);
  EXPECT_DOUBLE_EQ(d.wake_s, kT0 + kPeriod);
}

TEST(LockstepRound, ResendsAFrameAfterTheResendPeriod) {
  LockstepRound r = flying(2);
  const LockstepRound::Decision d = r.look(kT0 + kPeriod);
  EXPECT_EQ(d.step, Step::kResend);
  EXPECT_DOUBLE_EQ(d.wake_s, kT0 + 2.0 * kPeriod);
}

TEST(LockstepRound, TheResendPeriodStartsAgainWithTheResentFrames) {
  LockstepRound r = flying(2);
  const double resent = kT0 + kPeriod;
  ASSERT_EQ(r.look(resent).step, Step::kResend);
  EXPECT_EQ(r.look(resent + 0.5 * kPeriod).step, Step::kWait);
  EXPECT_EQ(r.look(resent + kPeriod).step, Step::kResend);
}

TEST(LockstepRound, AnAnswerPutsTheResendOff) {
  LockstepRound r = flying(2);
  const double answered = kT0 + 0.8 * kPeriod;
  r.answer(0, 0, false, answered);
  const LockstepRound::Decision d = r.look(kT0 + kPeriod);
  EXPECT_EQ(d.step, Step::kWait);
  EXPECT_DOUBLE_EQ(d.wake_s, answered + kPeriod);
  EXPECT_EQ(r.look(answered + kPeriod).step, Step::kResend);
}

TEST(LockstepRound, GivesUpOnAnAgentAfterTheTimeout) {
  LockstepRound r = flying(3, 2.0);
  r.answer(0, 0, false, kT0 + 0.01);
  r.answer(2, 0, false, kT0 + 0.01);
  EXPECT_NE(r.look(kT0 + 2.0).step, Step::kGiveUp);  // exactly the timeout: still waiting
  const LockstepRound::Decision d = r.look(kT0 + 2.01);
  EXPECT_EQ(d.step, Step::kGiveUp);
  EXPECT_EQ(d.unresponsive, std::vector<std::size_t>{1});
}

TEST(LockstepRound, AnAgentTakenForLostIsNotWaitedFor) {
  LockstepRound r = flying(2, 10.0);  // the hung limit (4 s) comes before the timeout
  r.answer(0, 0, false, kT0 + 0.01);
  const LockstepRound::Decision d = r.look(kT0 + limits(TimeMode::kLockstep).agent_hung_s + 0.01);
  ASSERT_EQ(d.lost.size(), 1u);
  EXPECT_EQ(d.lost[0].index, 1u);
  EXPECT_EQ(d.lost[0].reason, AgentsHealth::Loss::kHung);
  EXPECT_EQ(d.step, Step::kAdvance);
  EXPECT_TRUE(r.lost(1));
}

TEST(LockstepRound, AnExitSeenByTheLauncherLosesTheVehicleAtOnce) {
  LockstepRound r = flying(3, 10.0);
  r.trust_evidence();
  r.answer(0, 0, false, kT0 + 0.01);
  r.answer(1, 0, false, kT0 + 0.01);
  EXPECT_TRUE(r.exited(2, kT0 + 0.02));
  EXPECT_FALSE(r.exited(2, kT0 + 0.03));                 // said once
  const LockstepRound::Decision d = r.look(kT0 + 0.02);  // well within any lease
  ASSERT_EQ(d.lost.size(), 1u);
  EXPECT_EQ(d.lost[0].index, 2u);
  EXPECT_EQ(d.lost[0].reason, AgentsHealth::Loss::kExited);
  EXPECT_EQ(d.step, Step::kAdvance);
  EXPECT_TRUE(r.lost(2));
  EXPECT_TRUE(r.look(kT0 + 0.03).lost.empty());
}

TEST(LockstepRound, AnExitOfADoneVehicleDoesNotCount) {
  LockstepRound r = flying(2);
  r.answer(0, 0, true, kT0 + 0.01);
  EXPECT_FALSE(r.exited(0, kT0 + 0.02));
  EXPECT_FALSE(r.lost(0));
}

TEST(LockstepRound, WithTheLaunchersEvidenceNoWallClockRuleCutsALiveAgent) {
  LockstepRound r = flying(2, 30.0);
  r.trust_evidence();
  const HealthLimits l = limits(TimeMode::kLockstep);
  r.answer(0, 0, false, kT0 + 0.01);
  // A loaded machine: agent 1's token lapses and it answers only after far
  // more than the hung limit.
  EXPECT_FALSE(r.token(1, false, kT0 + 0.1));
  const LockstepRound::Decision d = r.look(kT0 + l.agent_hung_s + 1.0);
  EXPECT_TRUE(d.lost.empty());
  EXPECT_NE(d.step, Step::kAdvance);
  EXPECT_FALSE(r.lost(1));
  EXPECT_TRUE(r.answer(1, 0, false, kT0 + l.agent_hung_s + 2.0));
  EXPECT_EQ(r.look(kT0 + l.agent_hung_s + 2.0).step, Step::kAdvance);
}

TEST(LockstepRound, WithTheLaunchersEvidenceAHungAgentStillEndsTheRound) {
  LockstepRound r = flying(2, 6.0);
  r.trust_evidence();
  r.answer(0, 0, false, kT0 + 0.01);
  const LockstepRound::Decision d = r.look(kT0 + 6.01);
  EXPECT_EQ(d.step, Step::kGiveUp);
  EXPECT_EQ(d.unresponsive, std::vector<std::size_t>{1});
}

TEST(LockstepRound, InRealTimeTheLeasesStayBesideTheEvidence) {
  LockstepRound r = flying(2, 2.0, TimeMode::kRealtime);
  r.trust_evidence();
  r.answer(0, 0, false, kT0 + 0.5);
  EXPECT_TRUE(r.token(1, false, kT0 + 0.1));
  const auto lost = r.check(kT0 + 0.6);
  ASSERT_EQ(lost.size(), 1u);
  EXPECT_EQ(lost[0].reason, AgentsHealth::Loss::kLiveliness);
}

TEST(LockstepRound, ALostVehiclesAnswerDoesNotCount) {
  LockstepRound r = flying(2, 10.0);
  r.answer(0, 0, false, kT0 + 0.01);
  r.look(kT0 + 5.0);  // vehicle 1 hung
  r.begin(1);
  r.sent(kT0 + 5.0);
  EXPECT_FALSE(r.answer(1, 1, false, kT0 + 5.01));
  EXPECT_TRUE(r.answer(0, 1, false, kT0 + 5.01));
  EXPECT_EQ(r.look(kT0 + 5.01).step, Step::kAdvance);
}

TEST(LockstepRound, ALostTokenCountsOnlyOnceFlying) {
  LockstepRound r(2, TimeMode::kLockstep, limits(TimeMode::kLockstep), 2.0);
  EXPECT_FALSE(r.token(0, false, 1.0));  // a process that has not started properly
  r.start(kT0);
  EXPECT_TRUE(r.token(0, false, kT0 + 1.0));
  EXPECT_FALSE(r.token(0, true, kT0 + 1.1));  // regained
}

TEST(LockstepRound, ALostTokenOfADoneVehicleDoesNotCount) {
  LockstepRound r = flying(2);
  r.answer(0, 0, true, kT0 + 0.01);
  EXPECT_FALSE(r.token(0, false, kT0 + 1.0));
  EXPECT_TRUE(r.token(1, false, kT0 + 1.0));
}

TEST(LockstepRound, MissedDeadlinesCountOnlyWhileFlying) {
  LockstepRound r(1, TimeMode::kRealtime, limits(TimeMode::kRealtime), 2.0);
  EXPECT_FALSE(r.deadline_counts(0));
  r.start(kT0);
  EXPECT_TRUE(r.deadline_counts(0));
  r.finish();
  EXPECT_FALSE(r.deadline_counts(0));
}

TEST(LockstepRound, AMissedDeadlineOfADoneVehicleDoesNotCount) {
  LockstepRound r = flying(2, 2.0, TimeMode::kRealtime);
  r.answer(0, 0, true, kT0 + 0.001);
  EXPECT_FALSE(r.deadline_counts(0));
  EXPECT_TRUE(r.deadline_counts(1));
}

TEST(LockstepRound, LateAnswersAreTheLiveVehiclesWithoutOneAtTheTickEnd) {
  LockstepRound r = flying(3, 2.0, TimeMode::kRealtime);
  r.answer(1, 0, false, kT0 + 0.001);
  EXPECT_EQ(r.missing(), (std::vector<std::size_t>{0, 2}));
  r.begin(1);  // the next tick starts with no answer in
  r.sent(kT0 + 0.0025);
  EXPECT_EQ(r.missing(), (std::vector<std::size_t>{0, 1, 2}));
}

TEST(LockstepRound, AllDoneOnlyWhenEveryLiveVehicleIsDone) {
  LockstepRound r = flying(2);
  const std::vector<bool> down{true, true};
  r.answer(0, 0, true, kT0 + 0.01);
  r.answer(1, 0, false, kT0 + 0.01);
  EXPECT_FALSE(r.all_done(down));
  r.begin(1);
  r.sent(kT0 + 0.1);
  r.answer(0, 1, true, kT0 + 0.11);
  r.answer(1, 1, true, kT0 + 0.11);
  EXPECT_TRUE(r.all_done(down));
}

TEST(LockstepRound, ALostVehicleCountsAsDoneOnceDown) {
  LockstepRound r = flying(2, 10.0);
  r.answer(0, 0, true, kT0 + 0.01);
  r.look(kT0 + 5.0);  // vehicle 1 hung
  ASSERT_TRUE(r.lost(1));
  EXPECT_FALSE(r.all_done({false, false}));  // its autopilot is still landing it
  EXPECT_TRUE(r.all_done({false, true}));
}

TEST(LockstepRound, RejectsATimeoutThatIsNotAPositiveTime) {
  const HealthLimits l = limits(TimeMode::kLockstep);
  EXPECT_THROW(LockstepRound(1, TimeMode::kLockstep, l, 0.0), std::invalid_argument);
  EXPECT_THROW(LockstepRound(1, TimeMode::kLockstep, l, -1.0), std::invalid_argument);
}

}  // namespace
}  // namespace continuum::sim
