// The simulated PX4 vehicle's offboard rules (sim::Px4Vehicle), with
// fabricated times.
#include "continuum/sim/px4_vehicle.hpp"

#include <gtest/gtest.h>

namespace continuum::sim {
namespace {

namespace px4 = vehicle::px4;
using R = px4::Result;
using vehicle::Autopilot;

const px4::Command kSetOffboard{px4::kCmdDoSetMode, 1.0f, 6.0f};
const px4::Command kArm{px4::kCmdArmDisarm, 1.0f, 0.0f};
const px4::Command kDisarm{px4::kCmdArmDisarm, 0.0f, 0.0f};
const px4::Command kLand{px4::kCmdNavLand, 0.0f, 0.0f};

VehicleInterfaceParams params() {
  VehicleInterfaceParams p;
  p.setpoint_timeout_s = 0.5;  // COM_OF_LOSS_T
  return p;
}

// Streams OffboardControlMode at 60 Hz over [from, to).
void stream(Px4Vehicle& v, double from, double to) {
  for (double t = from; t < to; t += 1.0 / 60.0) {
    v.on_control_mode(t, true);
    v.tick(t, Autopilot::kNone);
  }
}

TEST(Px4Vehicle, NoOffboardWithoutTheProofOfLifeStream) {
  Px4Vehicle v(params(), false, std::nullopt);
  EXPECT_EQ(v.on_command(kSetOffboard, 0.0, true), R::kTemporarilyRejected);
  EXPECT_EQ(v.on_command(kArm, 0.0, true), R::kTemporarilyRejected);
  EXPECT_FALSE(v.armed());
  // A stream that asks for neither position nor velocity is no proof either.
  v.on_control_mode(1.0, false);
  EXPECT_EQ(v.on_command(kSetOffboard, 1.0, true), R::kTemporarilyRejected);
  // A stream that has stopped for longer than COM_OF_LOSS_T neither.
  stream(v, 1.0, 2.0);
  EXPECT_EQ(v.on_command(kSetOffboard, 2.6, true), R::kTemporarilyRejected);
  EXPECT_EQ(v.on_command(kSetOffboard, 2.2, true), R::kAccepted);
  EXPECT_EQ(v.nav_state(), px4::kNavStateOffboard);
}

TEST(Px4Vehicle, ArmsInOffboardAndTakesSetpointsUntilDisarmedOnTheGround) {
  Px4Vehicle v(params(), false, std::nullopt);
  stream(v, 0.0, 1.0);
  EXPECT_FALSE(v.takes_setpoints());
  EXPECT_EQ(v.on_command(kArm, 1.0, true), R::kTemporarilyRejected);  // not in offboard yet
  EXPECT_EQ(v.on_command(kSetOffboard, 1.0, true), R::kAccepted);
  EXPECT_EQ(v.on_command(kArm, 1.0, true), R::kAccepted);
  EXPECT_TRUE(v.armed());
  EXPECT_TRUE(v.takes_setpoints());
  EXPECT_FALSE(v.done());
  stream(v, 1.0, 20.0);
  EXPECT_TRUE(v.takes_setpoints());
  EXPECT_EQ(v.on_command(kDisarm, 20.0, false), R::kDenied);  // in the air
  EXPECT_EQ(v.on_command(kDisarm, 20.0, true), R::kAccepted);
  EXPECT_FALSE(v.armed());
  EXPECT_TRUE(v.done());
  EXPECT_FALSE(v.takes_setpoints());
}

TEST(Px4Vehicle, DeniesArmingWhenTold) {
  Px4Vehicle v(params(), true, std::nullopt);
  stream(v, 0.0, 1.0);
  EXPECT_EQ(v.on_command(kSetOffboard, 1.0, true), R::kAccepted);
  EXPECT_EQ(v.on_command(kArm, 1.0, true), R::kDenied);
  EXPECT_FALSE(v.armed());
  EXPECT_FALSE(v.done());
}

TEST(Px4Vehicle, OffboardLossHoldsThenTheAutopilotsDescentIsAutoLand) {
  Px4Vehicle v(params(), false, std::nullopt);
  stream(v, 0.0, 1.0);
  v.on_command(kSetOffboard, 1.0, true);
  v.on_command(kArm, 1.0, true);
  stream(v, 1.0, 5.0);
  // The stream stops: within COM_OF_LOSS_T still offboard, then hold.
  v.tick(5.4, Autopilot::kNone);
  EXPECT_EQ(v.nav_state(), px4::kNavStateOffboard);
  v.tick(5.6, Autopilot::kNone);
  EXPECT_EQ(v.nav_state(), px4::kNavStateAutoLoiter);
  EXPECT_FALSE(v.takes_setpoints());
  ASSERT_TRUE(v.take_mode_line());
  EXPECT_FALSE(v.take_mode_line());
  // A stream back does not return the vehicle to offboard by itself.
  stream(v, 5.7, 6.0);
  EXPECT_FALSE(v.takes_setpoints());
  EXPECT_EQ(v.on_command(kSetOffboard, 6.0, false), R::kTemporarilyRejected);
  v.tick(7.0, Autopilot::kDescending);
  EXPECT_EQ(v.nav_state(), px4::kNavStateAutoLand);
  v.tick(9.0, Autopilot::kLanded);  // auto-disarm after the landing
  EXPECT_FALSE(v.armed());
  EXPECT_TRUE(v.done());
}

TEST(Px4Vehicle, AnInjectedModeSwitchLeavesOffboardAtItsTime) {
  Px4Vehicle v(params(), false, 3.0);
  stream(v, 0.0, 1.0);
  v.on_command(kSetOffboard, 1.0, true);
  v.on_command(kArm, 1.0, true);
  stream(v, 1.0, 2.99);
  EXPECT_TRUE(v.takes_setpoints());
  stream(v, 2.99, 3.1);
  EXPECT_EQ(v.nav_state(), px4::kNavStateAutoLoiter);
  EXPECT_FALSE(v.takes_setpoints());
}

TEST(Px4Vehicle, LandCommandLeavesOffboardForAutoLand) {
  Px4Vehicle v(params(), false, std::nullopt);
  EXPECT_EQ(v.on_command(kLand, 0.0, true), R::kDenied);  // not flying
  stream(v, 0.0, 1.0);
  v.on_command(kSetOffboard, 1.0, true);
  v.on_command(kArm, 1.0, true);
  EXPECT_EQ(v.on_command(kLand, 2.0, false), R::kAccepted);
  EXPECT_EQ(v.nav_state(), px4::kNavStateAutoLand);
  EXPECT_FALSE(v.takes_setpoints());
}

TEST(Px4Vehicle, OtherModesAndCommandsAreUnsupported) {
  Px4Vehicle v(params(), false, std::nullopt);
  stream(v, 0.0, 1.0);
  EXPECT_EQ(v.on_command({px4::kCmdDoSetMode, 1.0f, 3.0f}, 1.0, true), R::kUnsupported);
  EXPECT_EQ(v.on_command({512, 0.0f, 0.0f}, 1.0, true), R::kUnsupported);
}

}  // namespace
}  // namespace continuum::sim
