// The message conversions the nodes use: what goes out comes back the same,
// field by field, and what does not fit a message is cut, not overrun.
#include <gtest/gtest.h>

#include <cmath>

#include "continuum/node/convert_roles.hpp"

namespace continuum::dds {
namespace {

TEST(Convert, AgentStatusReachesTheMonitorUnchanged) {
  agent::AgentStatus s;
  s.stamp_s = 12.5;
  s.mode = FlightMode::kMission;
  s.position_m = Vec3(1, 2, 3);
  s.velocity_m_s = Vec3(-0.5, 0.25, 0.125);
  s.desired_position_m = Vec3(1.5, 2.5, 3.5);
  s.global_desired_m = Vec3(4, 5, 6);
  s.mocap_gaps = 7;
  s.stale_neighbor_events = 3;
  s.using_fallback = true;
  msg::AgentState m;
  to_msg(s, m);
  m.id(4);
  m.tick(99);
  m.deadlines_missed(2);
  const monitor::StateFrame f = state_frame_from_msg(m, 5);
  EXPECT_EQ(f.id, 4);
  EXPECT_EQ(f.topic_id, 5);
  EXPECT_EQ(f.tick, 99u);
  EXPECT_DOUBLE_EQ(f.stamp_s, 12.5);
  EXPECT_EQ(f.mode, FlightMode::kMission);
  EXPECT_EQ(f.position_m, s.position_m);
  EXPECT_EQ(f.velocity_m_s, s.velocity_m_s);
  EXPECT_EQ(f.desired_position_m, s.desired_position_m);
  EXPECT_EQ(f.global_desired_m, s.global_desired_m);
  EXPECT_EQ(f.mocap_gaps, 7u);
  EXPECT_EQ(f.stale_neighbor_events, 3u);
  EXPECT_TRUE(f.using_fallback);
  EXPECT_EQ(f.deadlines_missed, 2u);
}

TEST(Convert, SensorFrameCarriesAtMostWhatTheMessageHolds) {
  sim::SensorFrame s;
  s.tick = 10;
  s.time_s = 0.025;
  s.imu.gyro_rad_s = Vec3(0.1, 0.2, 0.3);
  for (int i = 0; i < 3; ++i) {
    MocapSample m;
    m.stamp_s = i;
    m.position_m = Vec3(i, 0, 0);
    s.mocap.push_back(m);
  }
  msg::SensorFrame out;
  to_msg(s, out);
  EXPECT_EQ(out.tick(), 10u);
  EXPECT_EQ(from_msg(out.gyro_rad_s()), s.imu.gyro_rad_s);
  ASSERT_EQ(out.mocap_count(), out.mocap().size());
  for (std::size_t i = 0; i < out.mocap().size(); ++i)
    EXPECT_EQ(from_msg(out.mocap()[i]).position_m, s.mocap[i].position_m);
  s.mocap.clear();
  to_msg(s, out);
  EXPECT_EQ(out.mocap_count(), 0);
}

TEST(Convert, GroundTruthNamesItsCrashedVehicles) {
  msg::GroundTruth m;
  m.tick(3);
  m.contacts(1);
  sim::VehicleTruth a;
  a.id = 1;
  a.position_m = Vec3(1, 1, 1);
  sim::VehicleTruth b = a;
  b.id = 2;
  b.crashed = true;
  m.vehicles().resize(2);
  to_msg(a, m.vehicles()[0]);
  to_msg(b, m.vehicles()[1]);
  const monitor::TruthFrame f = truth_frame_from_msg(m);
  EXPECT_EQ(f.tick, 3u);
  EXPECT_EQ(f.contacts, 1u);
  EXPECT_EQ(f.positions_m.at(2), b.position_m);
  EXPECT_TRUE(f.attitudes.at(2).isApprox(b.attitude));
  EXPECT_EQ(f.crashed, std::set<int>{2});
}

TEST(Convert, MissionCommandKeepsItsTimes) {
  msg::MissionCommand m;
  m.seq(2);
  m.takeoff_time_s(1.0);
  m.mission_start_time_s(8.5);
  m.land_now(true);
  m.config_fingerprint(0xabcdefull);
  const monitor::MissionFrame f = mission_frame_from_msg(m);
  EXPECT_EQ(f.seq, 2u);
  EXPECT_DOUBLE_EQ(f.mission_start_time_s, 8.5);
  EXPECT_TRUE(f.land_now);
  EXPECT_EQ(f.config_fingerprint, 0xabcdefull);
}

}  // namespace
}  // namespace continuum::dds

namespace continuum::dds {
namespace {

// The setpoint interface's pair: a NaN component ("not controlled") and the
// arming flag survive the PX4-shaped message; times go out in microseconds.
TEST(Convert, SetpointKeepsItsUncontrolledAxesAndArming) {
  vehicle::VehicleSetpoint sp;
  sp.stamp_s = 12.345678;
  sp.armed = true;
  sp.position_m = Vec3(1.0, -2.0, vehicle::kNaN);
  sp.velocity_m_s = Vec3(0.0, 0.0, -0.3);
  sp.acceleration_m_s2 = Vec3(0.1, 0.2, 0.3);
  sp.yaw_rad = 0.5;
  msg::SetpointCommand m = to_msg(42, sp);
  EXPECT_EQ(m.tick(), 42u);
  EXPECT_EQ(m.setpoint().timestamp(), 12345678u);
  EXPECT_TRUE(std::isnan(m.setpoint().jerk()[0]));
  EXPECT_TRUE(std::isnan(m.setpoint().yawspeed()));
  const vehicle::VehicleSetpoint back = setpoint_from_msg(m);
  EXPECT_TRUE(back.armed);
  EXPECT_NEAR(back.stamp_s, sp.stamp_s, 1e-6);
  EXPECT_EQ(back.position_m.x(), 1.0);
  EXPECT_EQ(back.position_m.y(), -2.0);
  EXPECT_TRUE(std::isnan(back.position_m.z()));
  EXPECT_EQ(back.velocity_m_s, sp.velocity_m_s);
  EXPECT_EQ(back.acceleration_m_s2, sp.acceleration_m_s2);
  EXPECT_EQ(back.yaw_rad, 0.5);
  sp.armed = false;
  EXPECT_FALSE(setpoint_from_msg(to_msg(43, sp)).armed);
}

TEST(Convert, OdometryCarriesTheEstimateAndTheNewestFix) {
  vehicle::Odometry o;
  o.stamp_s = 3.5;
  o.valid = true;
  o.position_m = Vec3(1.0, 2.0, 1.5);
  o.velocity_m_s = Vec3(0.1, -0.2, 0.0);
  o.attitude = Quat(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  o.rate_rad_s = Vec3(0.01, 0.02, 0.03);
  o.last_fix_stamp_s = 3.46;
  o.mocap_gaps = 2;
  o.armed = true;
  o.saturated = true;
  o.failsafe = vehicle::Autopilot::kHolding;
  msg::VehicleFrame f;
  to_msg(1400, 3.5, o, 7, f);
  EXPECT_EQ(f.tick(), 1400u);
  EXPECT_EQ(f.odometry().timestamp(), 3500000u);
  EXPECT_EQ(f.odometry().quality(), 1);
  EXPECT_EQ(f.mocap_lost_total(), 7u);
  EXPECT_TRUE(std::isnan(f.odometry().position_variance()[0]));
  const vehicle::Odometry back = odometry_from_msg(f);
  EXPECT_TRUE(back.valid);
  EXPECT_EQ(back.stamp_s, 3.5);
  EXPECT_EQ(back.position_m, o.position_m);
  EXPECT_EQ(back.velocity_m_s, o.velocity_m_s);
  EXPECT_NEAR(back.attitude.angularDistance(o.attitude), 0.0, 1e-12);
  EXPECT_EQ(back.rate_rad_s, o.rate_rad_s);
  EXPECT_EQ(back.last_fix_stamp_s, 3.46);
  EXPECT_EQ(back.mocap_gaps, 2u);
  EXPECT_TRUE(back.armed);
  EXPECT_TRUE(back.saturated);
  EXPECT_EQ(back.failsafe, vehicle::Autopilot::kHolding);
  // No fix yet: invalid, and the stamp says so.
  vehicle::Odometry none;
  to_msg(0, 0.0, none, 0, f);
  EXPECT_EQ(f.odometry().quality(), 0);
  EXPECT_TRUE(std::isinf(odometry_from_msg(f).last_fix_stamp_s));
}

}  // namespace
}  // namespace continuum::dds
