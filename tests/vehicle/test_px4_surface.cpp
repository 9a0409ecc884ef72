// The one place frames and units change between the team (ENU, FLU, s) and
// PX4 (NED, FRD, float32, us), against hand-computed values.
#include "continuum/vehicle/px4_surface.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

namespace continuum::vehicle::px4 {
namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

Quat yaw_quat(double yaw_rad) { return Quat(Eigen::AngleAxisd(yaw_rad, Vec3::UnitZ())); }

void expect_same_rotation(const Quat& a, const Quat& b) {
  // q and -q are one rotation.
  EXPECT_NEAR(std::abs(a.dot(b)), 1.0, 1e-9)
      << a.coeffs().transpose() << " vs " << b.coeffs().transpose();
}

TEST(Px4Frames, PositionAndVelocityEnuToNed) {
  // East 1, north 2, up 3 is north 2, east 1, down -3.
  EXPECT_EQ(enu_to_ned(Vec3(1, 2, 3)), Vec3(2, 1, -3));
  EXPECT_EQ(ned_to_enu(Vec3(2, 1, -3)), Vec3(1, 2, 3));
  // A climb at 0.5 m/s while flying north-east at 1 m/s each way.
  EXPECT_EQ(enu_to_ned(Vec3(1.0, 1.0, 0.5)), Vec3(1.0, 1.0, -0.5));
}

TEST(Px4Frames, BodyRatesFluToFrd) {
  // Rolling right (FLU +x), pitching nose down (FLU +y), yawing left (FLU +z).
  EXPECT_EQ(flu_to_frd(Vec3(0.1, 0.2, 0.3)), Vec3(0.1, -0.2, -0.3));
  EXPECT_EQ(frd_to_flu(Vec3(0.1, -0.2, -0.3)), Vec3(0.1, 0.2, 0.3));
}

TEST(Px4Frames, YawOf30DegreesEnuIs60DegreesNed) {
  // 30 deg from east towards north is 60 deg from north towards east.
  EXPECT_NEAR(yaw_enu_to_ned(30 * kDeg), 60 * kDeg, 1e-12);
  EXPECT_NEAR(yaw_ned_to_enu(60 * kDeg), 30 * kDeg, 1e-12);
  // Facing east (the team's yaw 0) is PX4's 90 deg; west wraps to -90.
  EXPECT_NEAR(yaw_enu_to_ned(0.0), 90 * kDeg, 1e-12);
  EXPECT_NEAR(yaw_enu_to_ned(180 * kDeg), -90 * kDeg, 1e-12);
  EXPECT_NEAR(yaw_enu_to_ned(-120 * kDeg), -150 * kDeg, 1e-12);
}

TEST(Px4Frames, QuaternionOfALevelYawOf30Degrees) {
  // Level at yaw 30 deg ENU: in NED/FRD a rotation of 60 deg about down,
  // q = (cos 30, 0, 0, sin 30).
  const Quat q = enu_flu_to_ned_frd(yaw_quat(30 * kDeg));
  EXPECT_NEAR(q.w(), std::cos(30 * kDeg), 1e-12);
  EXPECT_NEAR(q.x(), 0.0, 1e-12);
  EXPECT_NEAR(q.y(), 0.0, 1e-12);
  EXPECT_NEAR(q.z(), std::sin(30 * kDeg), 1e-12);
  expect_same_rotation(ned_frd_to_enu_flu(q), yaw_quat(30 * kDeg));
}

TEST(Px4Frames, QuaternionMapsBodyVectorsConsistently) {
  // Any attitude: rotating a body vector then converting the world vector
  // equals converting both and rotating in PX4's frames.
  const Quat q_enu =
      (Eigen::AngleAxisd(0.3, Vec3::UnitX()) * Eigen::AngleAxisd(-0.2, Vec3::UnitY()) *
       Eigen::AngleAxisd(1.1, Vec3::UnitZ()))
          .normalized();
  const Quat q_ned = enu_flu_to_ned_frd(q_enu);
  const Vec3 body_flu(0.4, -1.2, 2.0);
  const Vec3 a = enu_to_ned(q_enu * body_flu);
  const Vec3 b = q_ned * flu_to_frd(body_flu);
  EXPECT_NEAR((a - b).norm(), 0.0, 1e-12);
  EXPECT_GE(q_ned.w(), 0.0);
  expect_same_rotation(ned_frd_to_enu_flu(q_ned), q_enu);
}

TEST(Px4Frames, MicrosecondStampsAndTicks) {
  EXPECT_EQ(to_us(1.5), 1'500'000u);
  EXPECT_EQ(to_us(-1.0), 0u);
  EXPECT_DOUBLE_EQ(from_us(2'500), 0.0025);
  // 400 Hz: a tick is 2500 us, and the stamp names the tick back exactly.
  EXPECT_EQ(tick_stamp_us(7, 400.0), 17'500u);
  for (std::uint64_t k : {0ull, 1ull, 6ull, 7ull, 123'457ull, 4'000'003ull})
    EXPECT_EQ(tick_of_stamp(tick_stamp_us(k, 400.0), 400.0), k);
}

TEST(Px4Frames, OdometryRoundTripsThroughFloat32Ned) {
  vehicle::Odometry o;
  o.valid = true;
  o.position_m = Vec3(1.25, -2.5, 1.5);
  o.velocity_m_s = Vec3(0.5, 0.25, -0.125);
  o.rate_rad_s = Vec3(0.01, 0.02, 0.03);
  o.attitude = yaw_quat(30 * kDeg);
  o.last_fix_stamp_s = 9.96;
  const Odometry m = to_px4(o, tick_stamp_us(4000, 400.0));
  EXPECT_EQ(m.timestamp_us, 10'000'000u);
  EXPECT_EQ(m.timestamp_sample_us, 9'960'000u);
  EXPECT_FLOAT_EQ(m.position[0], -2.5f);  // north
  EXPECT_FLOAT_EQ(m.position[1], 1.25f);  // east
  EXPECT_FLOAT_EQ(m.position[2], -1.5f);  // down
  EXPECT_FLOAT_EQ(m.velocity[2], 0.125f);
  EXPECT_FLOAT_EQ(m.angular_velocity[1], -0.02f);
  const vehicle::Odometry back = from_px4(m);
  EXPECT_TRUE(back.valid);
  EXPECT_NEAR((back.position_m - o.position_m).norm(), 0.0, 1e-6);
  EXPECT_NEAR((back.velocity_m_s - o.velocity_m_s).norm(), 0.0, 1e-6);
  EXPECT_NEAR((back.rate_rad_s - o.rate_rad_s).norm(), 0.0, 1e-6);
  EXPECT_NEAR(std::abs(back.attitude.dot(o.attitude)), 1.0, 1e-6);
  EXPECT_NEAR(back.last_fix_stamp_s, 9.96, 1e-9);
  EXPECT_DOUBLE_EQ(back.stamp_s, 10.0);
}

TEST(Px4Frames, AnEstimateWithoutAFixIsInvalidNaN) {
  const Odometry m = to_px4(vehicle::Odometry{}, 0);
  EXPECT_TRUE(std::isnan(m.position[0]));
  EXPECT_TRUE(std::isnan(m.q[0]));
  EXPECT_FALSE(from_px4(m).valid);
}

TEST(Px4Frames, SetpointKeepsNaNAsNotControlled) {
  VehicleSetpoint sp;
  sp.armed = true;
  sp.position_m = Vec3(1.0, 2.0, kNaN);  // z by velocity, as the paper's landing
  sp.velocity_m_s = Vec3(kNaN, kNaN, -0.3);
  sp.yaw_rad = 30 * kDeg;
  const Setpoint m = to_px4(sp, 1000);
  EXPECT_FLOAT_EQ(m.position[0], 2.0f);
  EXPECT_FLOAT_EQ(m.position[1], 1.0f);
  EXPECT_TRUE(std::isnan(m.position[2]));
  EXPECT_TRUE(std::isnan(m.velocity[0]));
  EXPECT_FLOAT_EQ(m.velocity[2], 0.3f);
  EXPECT_NEAR(m.yaw, 60 * kDeg, 1e-6);
  EXPECT_TRUE(std::isnan(m.yawspeed));
  const VehicleSetpoint back = from_px4(m, true);
  EXPECT_TRUE(back.armed);
  EXPECT_DOUBLE_EQ(back.position_m.x(), 1.0);
  EXPECT_TRUE(std::isnan(back.position_m.z()));
  EXPECT_NEAR(back.velocity_m_s.z(), -0.3, 1e-6);
  EXPECT_NEAR(back.yaw_rad, 30 * kDeg, 1e-6);
  // The team's "NaN yaw" (0, east) stays east in PX4, not PX4's "uncontrolled".
  sp.yaw_rad = kNaN;
  EXPECT_NEAR(to_px4(sp, 0).yaw, 90 * kDeg, 1e-6);
}

}  // namespace
}  // namespace continuum::vehicle::px4
