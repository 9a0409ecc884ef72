// Conversions between PX4's messages (any layout of dds/px4_types.hpp) and
// the PX4 surface's value types (vehicle/px4_surface.hpp), where the frames
// and units are converted. Templates: the field names are the same in every
// layout; what differs is in the Layout.
#pragma once

#include <algorithm>
#include <limits>
#include <type_traits>

#include "continuum/vehicle/px4_surface.hpp"

namespace continuum::dds::px4 {

namespace vp = vehicle::px4;

/// The agent's offboard heartbeat: position control, with velocity and
/// acceleration feed-forward.
template <class Layout>
typename Layout::OffboardControlMode offboard_control_mode(std::uint64_t stamp_us) {
  typename Layout::OffboardControlMode m;
  m.timestamp(stamp_us);
  m.position(true);
  m.velocity(true);
  m.acceleration(true);
  m.attitude(false);
  m.body_rate(false);
  Layout::direct_control_off(m);
  return m;
}

template <class M>
void to_msg(const vp::Odometry& o, M& m) {
  constexpr float nan = std::numeric_limits<float>::quiet_NaN();
  m.timestamp(o.timestamp_us);
  m.timestamp_sample(o.timestamp_sample_us);
  m.pose_frame(vp::kFrameNed);
  m.velocity_frame(vp::kFrameNed);
  m.position(o.position);
  m.q(o.q);
  m.velocity(o.velocity);
  m.angular_velocity(o.angular_velocity);
  m.position_variance({nan, nan, nan});
  m.orientation_variance({nan, nan, nan});
  m.velocity_variance({nan, nan, nan});
  m.reset_counter(0);
  m.quality(0);
}

template <class M>
vp::Odometry odometry_from_msg(const M& m) {
  vp::Odometry o;
  o.timestamp_us = m.timestamp();
  o.timestamp_sample_us = m.timestamp_sample();
  o.position = m.position();
  o.q = m.q();
  o.velocity = m.velocity();
  o.angular_velocity = m.angular_velocity();
  return o;
}

template <class M>
M to_msg(const vp::Setpoint& s) {
  constexpr float nan = std::numeric_limits<float>::quiet_NaN();
  M m;
  m.timestamp(s.timestamp_us);
  m.position(s.position);
  m.velocity(s.velocity);
  m.acceleration(s.acceleration);
  m.jerk({nan, nan, nan});
  m.yaw(s.yaw);
  m.yawspeed(s.yawspeed);
  return m;
}

template <class M>
vp::Setpoint setpoint_from_msg(const M& m) {
  vp::Setpoint s;
  s.timestamp_us = m.timestamp();
  s.position = m.position();
  s.velocity = m.velocity();
  s.acceleration = m.acceleration();
  s.yaw = m.yaw();
  s.yawspeed = m.yawspeed();
  return s;
}

/// A command from a companion computer (from_external) to system
/// `target_system`, component 1 (the autopilot), from system `source_system`.
template <class M>
M to_msg(const vp::Command& c, std::uint64_t stamp_us, int target_system, int source_system) {
  M m;
  m.timestamp(stamp_us);
  m.command(c.command);
  m.param1(c.param1);
  m.param2(c.param2);
  m.target_system(static_cast<std::remove_cvref_t<decltype(m.target_system())>>(target_system));
  m.target_component(1);
  m.source_system(static_cast<std::remove_cvref_t<decltype(m.source_system())>>(source_system));
  m.source_component(1);
  m.confirmation(0);
  m.from_external(true);
  return m;
}

template <class M>
vp::Command command_from_msg(const M& m) {
  return vp::Command{m.command(), m.param1(), m.param2()};
}

template <class M>
M to_msg(const vp::Ack& a, std::uint64_t stamp_us, int target_system) {
  M m;
  m.timestamp(stamp_us);
  m.command(a.command);
  m.result(static_cast<std::uint8_t>(a.result));
  m.target_system(static_cast<std::uint8_t>(target_system));
  m.target_component(1);
  m.from_external(false);
  return m;
}

template <class M>
vp::Ack ack_from_msg(const M& m) {
  return vp::Ack{m.command(), static_cast<vp::Result>(std::min<int>(m.result(), 6))};
}

template <class M>
M to_msg(const vp::Status& s, std::uint64_t stamp_us) {
  M m;
  m.timestamp(stamp_us);
  m.arming_state(s.armed ? vp::kArmingStateArmed : vp::kArmingStateDisarmed);
  m.nav_state(s.nav_state);
  m.nav_state_user_intention(s.nav_state);
  return m;
}

template <class M>
vp::Status status_from_msg(const M& m) {
  return vp::Status{m.arming_state() == vp::kArmingStateArmed, m.nav_state()};
}

}  // namespace continuum::dds::px4
