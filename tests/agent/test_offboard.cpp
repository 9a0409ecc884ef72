// The agent's PX4 offboard protocol (agent::Offboard) with fabricated times,
// acks and statuses.
#include "continuum/agent/offboard.hpp"

#include <gtest/gtest.h>

namespace continuum::agent {
namespace {

namespace px4 = vehicle::px4;
using Phase = Offboard::Phase;
using Failure = Offboard::Failure;

const px4::Command kSetOffboard{px4::kCmdDoSetMode, 1.0f, 6.0f};
const px4::Command kArm{px4::kCmdArmDisarm, 1.0f, 0.0f};
const px4::Command kDisarm{px4::kCmdArmDisarm, 0.0f, 0.0f};
const px4::Command kLand{px4::kCmdNavLand, 0.0f, 0.0f};
constexpr double kDt = 1.0 / 60.0;

Px4Params params() {
  Px4Params p;
  p.stream_before_offboard_s = 1.0;
  p.ack_timeout_s = 0.5;
  p.command_attempts = 3;
  p.odometry_timeout_s = 0.5;
  return p;
}

// Streams from t = 0 with the stack wanting to fly from 0.5 s, until the
// first command goes out; returns its time.
double stream_until_set_mode(Offboard& o) {
  for (double t = 0.0; t < 5.0; t += kDt) {
    const auto out = o.step(t, t >= 0.5);
    if (!out.empty()) {
      EXPECT_EQ(out, std::vector<px4::Command>{kSetOffboard});
      return t;
    }
  }
  ADD_FAILURE() << "no DO_SET_MODE";
  return 0.0;
}

// Arms: offboard and arming accepted; returns the time it flies.
double arm(Offboard& o) {
  double t = stream_until_set_mode(o);
  o.on_ack({px4::kCmdDoSetMode, px4::Result::kAccepted});
  t += kDt;
  EXPECT_EQ(o.step(t, true), std::vector<px4::Command>{kArm});
  EXPECT_EQ(o.phase(), Phase::kArming);
  o.on_ack({px4::kCmdArmDisarm, px4::Result::kAccepted});
  t += kDt;
  EXPECT_TRUE(o.step(t, true).empty());
  EXPECT_EQ(o.phase(), Phase::kFlying);
  return t;
}

TEST(Offboard, HappyPathStreamsASecondThenSetsModeArmsFliesAndDisarms) {
  Offboard o(params());
  EXPECT_TRUE(o.streaming());
  const double t_mode = stream_until_set_mode(o);
  // A second of proof-of-life stream before offboard is asked for.
  EXPECT_GE(t_mode, 1.0);
  EXPECT_LT(t_mode, 1.0 + 2 * kDt);
  EXPECT_EQ(o.phase(), Phase::kSettingMode);
  Offboard o2(params());
  double t = arm(o2);
  // Flying: the status shows offboard and armed; nothing to send.
  o2.on_status({true, px4::kNavStateOffboard});
  for (int i = 0; i < 600; ++i) EXPECT_TRUE(o2.step(t += kDt, true).empty());
  // The stack landed and disarmed its setpoint: disarm, and done on the ack.
  EXPECT_EQ(o2.step(t += kDt, false), std::vector<px4::Command>{kDisarm});
  EXPECT_EQ(o2.phase(), Phase::kDisarming);
  o2.on_ack({px4::kCmdArmDisarm, px4::Result::kAccepted});
  EXPECT_TRUE(o2.step(t += kDt, false).empty());
  EXPECT_EQ(o2.phase(), Phase::kDone);
  EXPECT_FALSE(o2.failed());
  EXPECT_TRUE(o2.streaming());
  EXPECT_FALSE(o2.take_failure_line());
}

TEST(Offboard, NoOffboardRequestWhileTheStackDoesNotWantToFly) {
  Offboard o(params());
  for (double t = 0.0; t < 10.0; t += kDt) EXPECT_TRUE(o.step(t, false).empty());
  EXPECT_EQ(o.phase(), Phase::kStreaming);
}

TEST(Offboard, DeniedArmingFailsWithTheReasonAndSendsNothingMore) {
  Offboard o(params());
  double t = stream_until_set_mode(o);
  o.on_ack({px4::kCmdDoSetMode, px4::Result::kAccepted});
  EXPECT_EQ(o.step(t += kDt, true), std::vector<px4::Command>{kArm});
  o.on_ack({px4::kCmdArmDisarm, px4::Result::kDenied});
  // On the ground: no land command.
  EXPECT_TRUE(o.step(t += kDt, true).empty());
  EXPECT_TRUE(o.failed());
  EXPECT_EQ(o.failure(), Failure::kArmingDenied);
  EXPECT_FALSE(o.streaming());
  const auto line = o.take_failure_line();
  ASSERT_TRUE(line);
  EXPECT_NE(line->find("arming denied"), std::string::npos) << *line;
  EXPECT_NE(line->find("denied"), std::string::npos) << *line;
  EXPECT_FALSE(o.take_failure_line());  // said once
  EXPECT_TRUE(o.step(t += kDt, true).empty());
}

TEST(Offboard, AnAckForAnotherCommandIsNotTheAnswer) {
  Offboard o(params());
  double t = stream_until_set_mode(o);
  o.on_ack({px4::kCmdNavLand, px4::Result::kDenied});
  EXPECT_TRUE(o.step(t += kDt, true).empty());
  EXPECT_EQ(o.phase(), Phase::kSettingMode);
}

TEST(Offboard, TemporarilyRejectedModeIsRetriedOnTheAckTimeout) {
  Offboard o(params());
  double t = stream_until_set_mode(o);
  const double sent = t;
  o.on_ack({px4::kCmdDoSetMode, px4::Result::kTemporarilyRejected});
  EXPECT_TRUE(o.step(t += kDt, true).empty());
  while (t + kDt < sent + 0.5) EXPECT_TRUE(o.step(t += kDt, true).empty());
  EXPECT_EQ(o.step(t += kDt, true), std::vector<px4::Command>{kSetOffboard});
  o.on_ack({px4::kCmdDoSetMode, px4::Result::kAccepted});
  EXPECT_EQ(o.step(t += kDt, true), std::vector<px4::Command>{kArm});
}

TEST(Offboard, AckTimeoutResendsThenGivesUp) {
  Offboard o(params());
  double t = stream_until_set_mode(o);
  int sent = 1;
  for (int i = 0; i < 200 && !o.failed(); ++i) {
    const auto out = o.step(t += kDt, true);
    if (!o.failed() && !out.empty()) {
      EXPECT_EQ(out, std::vector<px4::Command>{kSetOffboard});
      ++sent;
    }
  }
  EXPECT_EQ(sent, 3);  // vehicle.px4.command_attempts
  EXPECT_TRUE(o.failed());
  EXPECT_EQ(o.failure(), Failure::kAckTimeout);
  EXPECT_GE(t, 1.0 + 3 * 0.5 - kDt);
  EXPECT_LT(t, 1.0 + 3 * 0.5 + 4 * kDt);  // each resend on the first turn past its timeout
}

TEST(Offboard, OffboardLostMidFlightFailsAndLeavesPx4ItsFailsafe) {
  Offboard o(params());
  double t = arm(o);
  // The status trails the acks: a stale one (not yet offboard) is not a loss.
  o.on_status({false, 2});
  EXPECT_TRUE(o.step(t += kDt, true).empty());
  EXPECT_FALSE(o.failed());
  o.on_status({true, px4::kNavStateOffboard});
  for (int i = 0; i < 60; ++i) EXPECT_TRUE(o.step(t += kDt, true).empty());
  o.on_status({true, px4::kNavStateAutoLoiter});
  // No land command: PX4 is already flying its own failsafe.
  EXPECT_TRUE(o.step(t += kDt, true).empty());
  EXPECT_TRUE(o.failed());
  EXPECT_EQ(o.failure(), Failure::kOffboardLost);
  const auto line = o.take_failure_line();
  ASSERT_TRUE(line);
  EXPECT_NE(line->find("offboard lost"), std::string::npos) << *line;
}

TEST(Offboard, DisarmedInFlightFails) {
  Offboard o(params());
  double t = arm(o);
  o.on_status({true, px4::kNavStateOffboard});
  EXPECT_TRUE(o.step(t += kDt, true).empty());
  o.on_status({false, px4::kNavStateOffboard});
  EXPECT_TRUE(o.step(t += kDt, true).empty());
  EXPECT_EQ(o.failure(), Failure::kDisarmed);
}

TEST(Offboard, OdometryLostWhileFlyingAsksPx4ToLand) {
  Offboard o(params());
  const double t = arm(o);
  // The loss rule is on its own clock (the wall clock in real time).
  o.on_odometry(100.0);
  EXPECT_TRUE(o.check(100.4).empty());
  EXPECT_FALSE(o.failed());
  EXPECT_EQ(o.check(100.5), std::vector<px4::Command>{kLand});
  EXPECT_TRUE(o.failed());
  EXPECT_EQ(o.failure(), Failure::kOdometryLost);
  EXPECT_TRUE(o.step(t + kDt, true).empty());
  const auto line = o.take_failure_line();
  ASSERT_TRUE(line);
  EXPECT_NE(line->find("VEHICLE_CMD_NAV_LAND"), std::string::npos) << *line;
}

TEST(Offboard, OdometryNeverJudgedBeforeFlying) {
  Offboard o(params());
  o.on_odometry(0.0);
  EXPECT_TRUE(o.check(50.0).empty());
  EXPECT_FALSE(o.failed());
}

TEST(Offboard, RefusedOffboardModeFails) {
  Offboard o(params());
  double t = stream_until_set_mode(o);
  o.on_ack({px4::kCmdDoSetMode, px4::Result::kUnsupported});
  EXPECT_TRUE(o.step(t += kDt, true).empty());
  EXPECT_EQ(o.failure(), Failure::kModeRefused);
}

}  // namespace
}  // namespace continuum::agent
