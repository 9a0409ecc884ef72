#include "continuum/dds/convert.hpp"

namespace continuum::dds {

msg::Vec3 to_msg(const Vec3& v) {
  msg::Vec3 m;
  m.x(v.x());
  m.y(v.y());
  m.z(v.z());
  return m;
}

Vec3 from_msg(const msg::Vec3& v) { return {v.x(), v.y(), v.z()}; }

msg::Quat to_msg(const Quat& q) {
  msg::Quat m;
  m.w(q.w());
  m.x(q.x());
  m.y(q.y());
  m.z(q.z());
  return m;
}

Quat from_msg(const msg::Quat& q) { return Quat(q.w(), q.x(), q.y(), q.z()); }

msg::Mocap to_msg(const MocapSample& s) {
  msg::Mocap m;
  m.stamp_s(s.stamp_s);
  m.position_m(to_msg(s.position_m));
  m.attitude(to_msg(s.attitude));
  return m;
}

MocapSample from_msg(const msg::Mocap& m) {
  return {m.stamp_s(), from_msg(m.position_m()), from_msg(m.attitude())};
}

ImuSample imu_from_msg(const msg::SensorFrame& f) {
  return {f.imu_stamp_s(), from_msg(f.gyro_rad_s()), from_msg(f.accel_m_s2())};
}

AttitudeEstimate attitude_from_msg(const msg::SensorFrame& f) {
  return {f.attitude_stamp_s(), from_msg(f.attitude()), from_msg(f.rate_rad_s())};
}

msg::MotorCommand to_msg(std::uint64_t tick, const MotorCommand& c) {
  msg::MotorCommand m;
  m.tick(tick);
  for (int i = 0; i < kNumMotors; ++i) m.throttle()[i] = c.throttle[i];
  return m;
}

MotorCommand from_msg(const msg::MotorCommand& c) {
  MotorCommand out;
  for (int i = 0; i < kNumMotors; ++i) out.throttle[i] = c.throttle()[i];
  return out;
}

StateSample state_sample_from_msg(const msg::AgentState& s) {
  StateSample out;
  out.id = s.id();
  out.stamp_s = s.stamp_s();
  out.mode = s.mode();
  out.position_m = from_msg(s.position_m());
  out.velocity_m_s = from_msg(s.velocity_m_s());
  out.desired_position_m = from_msg(s.desired_position_m());
  out.global_desired_m = from_msg(s.global_desired_m());
  return out;
}

}  // namespace continuum::dds
