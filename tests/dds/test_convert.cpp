// The message conversions the nodes use: what goes out comes back the same,
// field by field, and what does not fit a message is cut, not overrun.
#include <gtest/gtest.h>

#include "continuum/dds/convert_roles.hpp"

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
