#include "continuum/dds/convert_roles.hpp"

#include <algorithm>

namespace continuum::dds {

void to_msg(const sim::SensorFrame& s, msg::SensorFrame& out) {
  out.tick(s.tick);
  out.time_s(s.time_s);
  out.imu_stamp_s(s.imu.stamp_s);
  out.gyro_rad_s(to_msg(s.imu.gyro_rad_s));
  out.accel_m_s2(to_msg(s.imu.accel_m_s2));
  out.attitude_stamp_s(s.attitude.stamp_s);
  out.attitude(to_msg(s.attitude.attitude));
  out.rate_rad_s(to_msg(s.attitude.rate_rad_s));
  const std::size_t n = std::min<std::size_t>(s.mocap.size(), out.mocap().size());
  out.mocap_count(static_cast<std::uint8_t>(n));
  for (std::size_t i = 0; i < n; ++i) out.mocap()[i] = to_msg(s.mocap[i]);
  out.mocap_lost_total(s.mocap_lost_total);
}

void to_msg(const sim::VehicleTruth& t, msg::VehicleTruth& out) {
  out.id(t.id);
  out.position_m(to_msg(t.position_m));
  out.velocity_m_s(to_msg(t.velocity_m_s));
  out.attitude(to_msg(t.attitude));
  out.on_ground(t.on_ground);
  out.crashed(t.crashed);
  out.motors_stopped(t.motors_stopped);
}

void to_msg(const agent::AgentStatus& s, msg::AgentState& out) {
  out.stamp_s(s.stamp_s);
  out.mode(static_cast<std::uint8_t>(s.mode));
  out.position_m(to_msg(s.position_m));
  out.velocity_m_s(to_msg(s.velocity_m_s));
  out.desired_position_m(to_msg(s.desired_position_m));
  out.global_desired_m(to_msg(s.global_desired_m));
  out.mocap_gaps(s.mocap_gaps);
  out.stale_neighbor_events(s.stale_neighbor_events);
  out.using_fallback(s.using_fallback);
}

monitor::StateFrame state_frame_from_msg(const msg::AgentState& m, int topic_id) {
  monitor::StateFrame f;
  f.id = m.id();
  f.topic_id = topic_id;
  f.velocity_m_s = from_msg(m.velocity_m_s());
  f.tick = m.tick();
  f.stamp_s = m.stamp_s();
  f.mode = static_cast<FlightMode>(m.mode());
  f.position_m = from_msg(m.position_m());
  f.desired_position_m = from_msg(m.desired_position_m());
  f.global_desired_m = from_msg(m.global_desired_m());
  f.mission_complete = m.mission_complete();
  f.config_fingerprint = m.config_fingerprint();
  f.using_fallback = m.using_fallback();
  f.mocap_gaps = m.mocap_gaps();
  f.stale_neighbor_events = m.stale_neighbor_events();
  f.link_lost = m.link_lost();
  f.rejected_samples = m.rejected_samples();
  f.deadlines_missed = m.deadlines_missed();
  return f;
}

monitor::TruthFrame truth_frame_from_msg(const msg::GroundTruth& m) {
  monitor::TruthFrame f;
  f.tick = m.tick();
  f.time_s = m.time_s();
  f.contacts = m.contacts();
  for (const auto& v : m.vehicles()) {
    f.positions_m[v.id()] = from_msg(v.position_m());
    if (v.crashed()) f.crashed.insert(v.id());
  }
  return f;
}

monitor::MissionFrame mission_frame_from_msg(const msg::MissionCommand& m) {
  monitor::MissionFrame f;
  f.seq = m.seq();
  f.takeoff_time_s = m.takeoff_time_s();
  f.mission_start_time_s = m.mission_start_time_s();
  f.land_now = m.land_now();
  f.config_fingerprint = m.config_fingerprint();
  return f;
}

}  // namespace continuum::dds
