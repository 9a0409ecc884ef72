#include "continuum/node/convert_roles.hpp"

#include <algorithm>
#include <cmath>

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

namespace {

std::uint64_t to_us(double t_s) {
  return t_s <= 0.0 ? 0 : static_cast<std::uint64_t>(std::llround(t_s * 1e6));
}

template <std::size_t N>
void put(std::array<double, N>& out, const Vec3& v) {
  for (int i = 0; i < 3; ++i) out[static_cast<std::size_t>(i)] = v[i];
}

Vec3 get(const std::array<double, 3>& a) { return Vec3(a[0], a[1], a[2]); }

}  // namespace

void to_msg(std::uint64_t tick, double time_s, const vehicle::Odometry& o,
            std::uint64_t mocap_lost_total, msg::VehicleFrame& out) {
  out.tick(tick);
  out.time_s(time_s);
  msg::VehicleOdometry& od = out.odometry();
  od.timestamp(to_us(time_s));
  od.timestamp_sample(to_us(o.stamp_s));
  od.pose_frame(1);
  put(od.position(), o.position_m);
  od.q() = {o.attitude.w(), o.attitude.x(), o.attitude.y(), o.attitude.z()};
  od.velocity_frame(1);
  put(od.velocity(), o.velocity_m_s);
  put(od.angular_velocity(), o.rate_rad_s);
  od.position_variance() = {vehicle::kNaN, vehicle::kNaN, vehicle::kNaN};
  od.orientation_variance() = {vehicle::kNaN, vehicle::kNaN, vehicle::kNaN};
  od.velocity_variance() = {vehicle::kNaN, vehicle::kNaN, vehicle::kNaN};
  od.reset_counter(0);
  od.quality(o.valid ? 1 : 0);
  out.last_fix_stamp_s(o.last_fix_stamp_s);
  out.mocap_gaps(o.mocap_gaps);
  out.armed(o.armed);
  out.saturated(o.saturated);
  out.failsafe(o.failsafe);
  out.mocap_lost_total(mocap_lost_total);
}

vehicle::Odometry odometry_from_msg(const msg::VehicleFrame& m) {
  const msg::VehicleOdometry& od = m.odometry();
  vehicle::Odometry o;
  // The estimate's own time is in the frame exactly; the microseconds are
  // for a bridge.
  o.stamp_s = m.time_s();
  o.valid = od.quality() > 0;
  o.position_m = get(od.position());
  o.velocity_m_s = get(od.velocity());
  o.attitude = Quat(od.q()[0], od.q()[1], od.q()[2], od.q()[3]);
  o.rate_rad_s = get(od.angular_velocity());
  o.last_fix_stamp_s = m.last_fix_stamp_s();
  o.mocap_gaps = m.mocap_gaps();
  o.armed = m.armed();
  o.saturated = m.saturated();
  o.failsafe = m.failsafe();
  return o;
}

msg::SetpointCommand to_msg(std::uint64_t tick, const vehicle::VehicleSetpoint& sp) {
  msg::SetpointCommand m;
  m.tick(tick);
  msg::TrajectorySetpoint& t = m.setpoint();
  t.timestamp(to_us(sp.stamp_s));
  put(t.position(), sp.position_m);
  put(t.velocity(), sp.velocity_m_s);
  put(t.acceleration(), sp.acceleration_m_s2);
  t.jerk() = {vehicle::kNaN, vehicle::kNaN, vehicle::kNaN};
  t.yaw(sp.yaw_rad);
  t.yawspeed(vehicle::kNaN);
  m.armed(sp.armed);
  return m;
}

vehicle::VehicleSetpoint setpoint_from_msg(const msg::SetpointCommand& m) {
  const msg::TrajectorySetpoint& t = m.setpoint();
  vehicle::VehicleSetpoint sp;
  sp.stamp_s = static_cast<double>(t.timestamp()) * 1e-6;
  sp.armed = m.armed();
  sp.position_m = get(t.position());
  sp.velocity_m_s = get(t.velocity());
  sp.acceleration_m_s2 = get(t.acceleration());
  sp.yaw_rad = t.yaw();
  return sp;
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
  f.guard_breaches = m.guard_breaches();
  f.guard_tripped = m.guard_tripped();
  return f;
}

monitor::TruthFrame truth_frame_from_msg(const msg::GroundTruth& m) {
  monitor::TruthFrame f;
  f.tick = m.tick();
  f.time_s = m.time_s();
  f.contacts = m.contacts();
  for (const auto& v : m.vehicles()) {
    f.positions_m[v.id()] = from_msg(v.position_m());
    f.attitudes[v.id()] = from_msg(v.attitude());
    if (v.crashed()) f.crashed.insert(v.id());
    if (v.on_ground() || v.crashed() || v.motors_stopped()) f.down.insert(v.id());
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
