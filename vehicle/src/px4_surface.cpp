#include "continuum/vehicle/px4_surface.hpp"

#include <cmath>
#include <limits>
#include <numbers>

namespace continuum::vehicle::px4 {

namespace {

constexpr float kNaNf = std::numeric_limits<float>::quiet_NaN();

std::array<float, 3> to_f(const Vec3& v) {
  return {static_cast<float>(v.x()), static_cast<float>(v.y()), static_cast<float>(v.z())};
}
Vec3 to_d(const std::array<float, 3>& v) { return Vec3(v[0], v[1], v[2]); }

double wrap_pi(double a) {
  const double two_pi = 2.0 * std::numbers::pi;
  a = std::fmod(a + std::numbers::pi, two_pi);
  if (a < 0.0) a += two_pi;
  return a - std::numbers::pi;
}

// The rotation ENU -> NED (x and y swapped, z negated): a half turn about
// (1, 1, 0)/sqrt(2); FLU -> FRD: a half turn about x.
const Quat& ned_from_enu() {
  static const Quat q(0.0, std::numbers::sqrt2 / 2, std::numbers::sqrt2 / 2, 0.0);
  return q;
}
const Quat& flu_from_frd() {
  static const Quat q(0.0, 1.0, 0.0, 0.0);
  return q;
}

}  // namespace

const char* to_string(Result r) {
  switch (r) {
    case Result::kAccepted:
      return "accepted";
    case Result::kTemporarilyRejected:
      return "temporarily rejected";
    case Result::kDenied:
      return "denied";
    case Result::kUnsupported:
      return "unsupported";
    case Result::kFailed:
      return "failed";
    case Result::kInProgress:
      return "in progress";
    case Result::kCancelled:
      return "cancelled";
  }
  return "unknown result";
}

Vec3 enu_to_ned(const Vec3& v) { return Vec3(v.y(), v.x(), -v.z()); }
Vec3 ned_to_enu(const Vec3& v) { return enu_to_ned(v); }
Vec3 flu_to_frd(const Vec3& v) { return Vec3(v.x(), -v.y(), -v.z()); }
Vec3 frd_to_flu(const Vec3& v) { return flu_to_frd(v); }

// Both fixed rotations are half turns, each its own inverse, so one formula
// converts either way; w >= 0 keeps one of the two equal quaternions.
namespace {
Quat convert_attitude(const Quat& q) {
  Quat r = (ned_from_enu() * q * flu_from_frd()).normalized();
  if (r.w() < 0.0) r.coeffs() = -r.coeffs();
  return r;
}
}  // namespace
Quat enu_flu_to_ned_frd(const Quat& q) { return convert_attitude(q); }
Quat ned_frd_to_enu_flu(const Quat& q) { return convert_attitude(q); }

double yaw_enu_to_ned(double yaw_rad) { return wrap_pi(std::numbers::pi / 2 - yaw_rad); }
double yaw_ned_to_enu(double yaw_rad) { return wrap_pi(std::numbers::pi / 2 - yaw_rad); }

std::uint64_t to_us(double t_s) {
  return t_s <= 0.0 ? 0 : static_cast<std::uint64_t>(std::llround(t_s * 1e6));
}
double from_us(std::uint64_t t_us) { return static_cast<double>(t_us) * 1e-6; }

std::uint64_t tick_stamp_us(std::uint64_t tick, double control_rate_hz) {
  return static_cast<std::uint64_t>(
      std::llround(static_cast<double>(tick) * 1e6 / control_rate_hz));
}
std::uint64_t tick_of_stamp(std::uint64_t stamp_us, double control_rate_hz) {
  return static_cast<std::uint64_t>(
      std::llround(static_cast<double>(stamp_us) * control_rate_hz / 1e6));
}

Odometry to_px4(const vehicle::Odometry& o, std::uint64_t stamp_us) {
  Odometry m;
  m.timestamp_us = stamp_us;
  m.timestamp_sample_us = std::isfinite(o.last_fix_stamp_s) ? to_us(o.last_fix_stamp_s) : stamp_us;
  if (!o.valid) {
    m.position = m.velocity = m.angular_velocity = {kNaNf, kNaNf, kNaNf};
    m.q = {kNaNf, kNaNf, kNaNf, kNaNf};
    return m;
  }
  m.position = to_f(enu_to_ned(o.position_m));
  m.velocity = to_f(enu_to_ned(o.velocity_m_s));
  m.angular_velocity = to_f(flu_to_frd(o.rate_rad_s));
  const Quat q = enu_flu_to_ned_frd(o.attitude);
  m.q = {static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
         static_cast<float>(q.z())};
  return m;
}

vehicle::Odometry from_px4(const Odometry& m) {
  vehicle::Odometry o;
  o.stamp_s = from_us(m.timestamp_us);
  const Vec3 p = to_d(m.position);
  const Quat q(m.q[0], m.q[1], m.q[2], m.q[3]);
  o.valid = p.allFinite() && q.coeffs().allFinite() && q.norm() > 0.5;
  if (!o.valid) return o;
  o.position_m = ned_to_enu(p);
  o.velocity_m_s = ned_to_enu(to_d(m.velocity));
  o.rate_rad_s = frd_to_flu(to_d(m.angular_velocity));
  o.attitude = ned_frd_to_enu_flu(q);
  o.last_fix_stamp_s = from_us(m.timestamp_sample_us);
  return o;
}

Setpoint to_px4(const VehicleSetpoint& sp, std::uint64_t stamp_us) {
  Setpoint m;
  m.timestamp_us = stamp_us;
  m.position = to_f(enu_to_ned(sp.position_m));
  m.velocity = to_f(enu_to_ned(sp.velocity_m_s));
  m.acceleration = to_f(enu_to_ned(sp.acceleration_m_s2));
  // The team's "NaN yaw: 0" is ENU's 0, east; PX4 would read NaN as "not controlled".
  m.yaw = static_cast<float>(yaw_enu_to_ned(std::isnan(sp.yaw_rad) ? 0.0 : sp.yaw_rad));
  m.yawspeed = kNaNf;
  return m;
}

VehicleSetpoint from_px4(const Setpoint& m, bool armed) {
  VehicleSetpoint sp;
  sp.stamp_s = from_us(m.timestamp_us);
  sp.armed = armed;
  sp.position_m = ned_to_enu(to_d(m.position));
  sp.velocity_m_s = ned_to_enu(to_d(m.velocity));
  sp.acceleration_m_s2 = ned_to_enu(to_d(m.acceleration));
  sp.yaw_rad = std::isnan(m.yaw) ? 0.0 : yaw_ned_to_enu(m.yaw);
  return sp;
}

}  // namespace continuum::vehicle::px4
