// The lost-vehicle clearance rule (lost_clearance.hpp) on fabricated plans:
// the paper's team at rest (clear, by its reference distances), contracting
// only (clear), killed mid-contraction before the square (not clear), the
// two interfaces' obstacles (a hold, a ballistic drift) and the 3-D fall.
#include "continuum/lost_clearance.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

namespace continuum {
namespace {

constexpr double kStart_s = 7.0;  // the plan's start (simulated)

TeamConfig paper(VehicleInterface iface = VehicleInterface::kSetpoint) {
  TeamConfig cfg = load_team_config(std::string(CONTINUUM_SOURCE_DIR) + "/config/five_agent.yaml");
  cfg.vehicle.interface = iface;
  return cfg;
}

TEST(LostVehiclePath, SetpointFliesOnForTheTimeoutThenHoldsAndLandsVertically) {
  const Eigen::Vector2d p(1.0, 2.0), v(0.4, -0.2);
  const auto o = lost_vehicle_path(p, v, 1.5, VehicleInterface::kSetpoint, 0.5);
  ASSERT_EQ(o.size(), 2u);
  EXPECT_TRUE(o[0].isApprox(p));
  EXPECT_TRUE(o[1].isApprox(Eigen::Vector2d(1.2, 1.9)));
  const Eigen::Vector3d p3(1.0, 2.0, 1.5), v3(0.4, -0.2, 0.0);
  const auto o3 = lost_vehicle_path(p3, v3, 0.0, VehicleInterface::kSetpoint, 0.5);
  ASSERT_EQ(o3.size(), 3u);
  EXPECT_TRUE(o3[2].isApprox(Eigen::Vector3d(1.2, 1.9, 0.0)));
}

TEST(LostVehiclePath, MotorsFallDriftingWithTheirVelocity) {
  const Eigen::Vector2d p(0.0, 0.0), v(0.5, 0.0);
  const auto o = lost_vehicle_path(p, v, 1.5, VehicleInterface::kMotors, 0.5);
  ASSERT_EQ(o.size(), 2u);
  // sqrt(2 h / g) = 0.5530 s of fall at 0.5 m/s.
  EXPECT_NEAR(o[1](0), 0.5 * std::sqrt(2.0 * 1.5 / kClearanceGravity_m_s2), 1e-12);
  const Eigen::Vector3d p3(0.0, 0.0, 2.0), v3(0.5, 0.0, 1.0);
  const auto o3 = lost_vehicle_path(p3, v3, 0.0, VehicleInterface::kMotors, 0.5);
  EXPECT_NEAR(o3.back()(2), 0.0, 1e-12);  // on the ground
  const double g = kClearanceGravity_m_s2, t = (1.0 + std::sqrt(1.0 + 4.0 * g)) / g;
  EXPECT_NEAR(o3.back()(0), 0.5 * t, 1e-12);
  double top = 0.0;
  for (const auto& x : o3) top = std::max(top, x(2));
  EXPECT_GT(top, 2.0);  // it rose first: the climb it had
}

TEST(DistanceToPath, PointAndSegment) {
  const std::vector<Eigen::VectorXd> seg{Eigen::Vector2d(0, 0), Eigen::Vector2d(2, 0)};
  EXPECT_DOUBLE_EQ(distance_to_path(Eigen::Vector2d(1, 1), seg), 1.0);
  EXPECT_DOUBLE_EQ(distance_to_path(Eigen::Vector2d(3, 0), seg), 1.0);
  EXPECT_DOUBLE_EQ(distance_to_path(Eigen::Vector2d(-3, 4), {Eigen::Vector2d(0, 0)}), 5.0);
  EXPECT_THROW(distance_to_path(Eigen::Vector2d(0, 0), {}), std::invalid_argument);
}

TEST(LostClearance, ATeamAtRestIsClearByItsReferenceDistances) {
  TeamConfig cfg = paper();
  cfg.plan.waypoints.resize(1);  // the reference, held
  const LostClearance c = lost_clearance(cfg, {5}, {kStart_s + 1.0}, kStart_s);
  EXPECT_TRUE(c.clear);
  EXPECT_DOUBLE_EQ(c.required_m, 2 * 0.28 + 2 * 0.40);
  EXPECT_NEAR(c.clearance_m, 2 * 0.8638, 1e-9);  // follower 4, the nearest
  EXPECT_EQ(c.closest_agent, 4);
  EXPECT_NEAR(c.hold_clearance_m, c.clearance_m, 1e-12);
}

TEST(LostClearance, AContractionAwayFromTheLostLeaderIsClear) {
  TeamConfig cfg = paper();
  cfg.plan.waypoints.resize(2);  // the reference, then contracted to 0.788
  const LostClearance c = lost_clearance(cfg, {3}, {kStart_s}, kStart_s);
  EXPECT_TRUE(c.clear);
  // Followers 4 and 5 end nearest to 3's spot: |(0.788 0.8638, 2.7251 + 0.788 0.4987)|.
  // (The config rounds the reference to 0.1 mm.)
  EXPECT_NEAR(c.clearance_m, std::hypot(0.788 * 0.8638, 2.7251 + 0.788 * 0.4987), 1e-4);
  EXPECT_NEAR(c.closest_at_s, kStart_s + 3.75, 1e-9);
}

TEST(LostClearance, KilledMidContractionThePlanTakesATeammateThroughIt) {
  // Agent 5 at t = 10.42 s of the paper's flight (plan time 3.42 s, the
  // contraction nearly done); the square then takes follower 4 (1 m to
  // its left) across the spot where 5 holds.
  for (VehicleInterface iface : {VehicleInterface::kSetpoint, VehicleInterface::kMotors}) {
    const LostClearance c = lost_clearance(paper(iface), {5}, {kStart_s + 3.42}, kStart_s);
    EXPECT_FALSE(c.clear) << to_string(iface);
    EXPECT_LT(c.clearance_m, c.required_m);
    EXPECT_EQ(c.closest_agent, 4) << to_string(iface);
    EXPECT_GT(c.closest_at_s, kStart_s + 3.75);  // during the square's first side
    // Holding where the team is keeps the theorem's distances.
    EXPECT_GE(c.hold_clearance_m, 0.788 * 2 * 0.8638 - 0.05);
    std::printf(
        "%s: agent 5 lost at plan time 3.42 s: clearance %.4f m (agent %d at plan time %.4f s), "
        "required %.4f m, holding %.4f m\n",
        to_string(iface), c.clearance_m, c.closest_agent, c.closest_at_s - kStart_s, c.required_m,
        c.hold_clearance_m);
  }
}

TEST(LostClearance, MotorsDriftFartherThanASetpointHoldWhenMovingFast) {
  TeamConfig cfg = paper();
  cfg.plan.waypoints.resize(2);
  // Plan time 1.875 s: mid-contraction, the quintic's peak speed.
  const LostClearance sp = lost_clearance(cfg, {5}, {kStart_s + 1.875}, kStart_s);
  cfg.vehicle.interface = VehicleInterface::kMotors;
  const LostClearance mo = lost_clearance(cfg, {5}, {kStart_s + 1.875}, kStart_s);
  ASSERT_EQ(sp.obstacle.size(), 2u);
  ASSERT_EQ(mo.obstacle.size(), 2u);
  EXPECT_TRUE(sp.obstacle[0].isApprox(mo.obstacle[0]));
  const double fall_s = std::sqrt(2.0 * cfg.team.altitude_m / kClearanceGravity_m_s2);
  EXPECT_NEAR((mo.obstacle[1] - mo.obstacle[0]).norm() / (sp.obstacle[1] - sp.obstacle[0]).norm(),
              fall_s / cfg.vehicle.setpoint_timeout_s, 1e-9);
  EXPECT_GT((sp.obstacle[1] - sp.obstacle[0]).norm(), 0.0);  // it was moving
}

TEST(LostClearance, EveryEarlierLossIsAnObstacleToo) {
  TeamConfig cfg = paper();
  cfg.plan.waypoints.resize(1);
  const LostClearance one = lost_clearance(cfg, {3}, {kStart_s}, kStart_s);
  const LostClearance two = lost_clearance(cfg, {5, 3}, {kStart_s, kStart_s + 1.0}, kStart_s);
  EXPECT_NEAR(two.clearance_m, 2 * 0.8638, 1e-9);  // 4 next to 5's spot
  EXPECT_GT(one.clearance_m, two.clearance_m);
  EXPECT_THROW(lost_clearance(cfg, {9}, {kStart_s}, kStart_s), std::invalid_argument);
  EXPECT_THROW(lost_clearance(cfg, {5}, {}, kStart_s), std::invalid_argument);
}

}  // namespace
}  // namespace continuum
