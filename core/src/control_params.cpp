#include "continuum/control_params.hpp"

#include <string>

namespace continuum {

const char* to_string(EstimatorKind k) {
  switch (k) {
    case EstimatorKind::kDerivativeFilter:
      return "derivative_filter";
    case EstimatorKind::kLatencyCompensated:
      return "latency_compensated";
  }
  return "unknown";
}

namespace {

constexpr double kGravity_m_s2 = 9.80665;

enum class Bound { kPositive, kNonNegative };

// Reads `key` (keeping `value` when absent) and enforces its sign.
void read(const yaml::Node& n, const char* key, double& value, Bound b) {
  auto c = n.optional(key);
  if (!c) return;
  const double v = c->as<double>();
  if (b == Bound::kPositive && !(v > 0.0)) c->fail("must be > 0, found " + c->raw().Scalar());
  if (b == Bound::kNonNegative && v < 0.0) c->fail("must be >= 0, found " + c->raw().Scalar());
  value = v;
}

void read(const yaml::Node& n, const char* key, bool& value) { value = n.get<bool>(key, value); }

void parse_position(const yaml::Node& n, PositionGains& g) {
  n.allow_keys({"kp_xy", "kp_z", "accel_xy", "accel_z", "max_speed_xy", "max_speed_z"});
  read(n, "kp_xy", g.kp_xy_1_s, Bound::kNonNegative);
  read(n, "kp_z", g.kp_z_1_s, Bound::kNonNegative);
  read(n, "accel_xy", g.accel_xy_m_s2, Bound::kPositive);
  read(n, "accel_z", g.accel_z_m_s2, Bound::kPositive);
  read(n, "max_speed_xy", g.max_speed_xy_m_s, Bound::kPositive);
  read(n, "max_speed_z", g.max_speed_z_m_s, Bound::kPositive);
}

void parse_velocity(const yaml::Node& n, VelocityGains& g) {
  n.allow_keys({"kp_xy", "ki_xy", "kd_xy", "kp_z", "ki_z", "kd_z", "i_max_xy", "i_max_z",
                "max_accel_xy", "max_accel_up", "max_accel_down", "max_tilt", "drag_compensation"});
  read(n, "kp_xy", g.kp_xy_1_s, Bound::kNonNegative);
  read(n, "ki_xy", g.ki_xy_1_s2, Bound::kNonNegative);
  read(n, "kd_xy", g.kd_xy, Bound::kNonNegative);
  read(n, "kp_z", g.kp_z_1_s, Bound::kNonNegative);
  read(n, "ki_z", g.ki_z_1_s2, Bound::kNonNegative);
  read(n, "kd_z", g.kd_z, Bound::kNonNegative);
  read(n, "i_max_xy", g.i_max_xy_m_s2, Bound::kNonNegative);
  read(n, "i_max_z", g.i_max_z_m_s2, Bound::kNonNegative);
  read(n, "max_accel_xy", g.max_accel_xy_m_s2, Bound::kPositive);
  read(n, "max_accel_up", g.max_accel_up_m_s2, Bound::kPositive);
  read(n, "max_accel_down", g.max_accel_down_m_s2, Bound::kPositive);
  read(n, "max_tilt", g.max_tilt_rad, Bound::kPositive);
  read(n, "drag_compensation", g.drag_compensation);
  if (auto c = n.optional("max_accel_down"); c && g.max_accel_down_m_s2 >= kGravity_m_s2)
    c->fail("must be below g (9.80665 m/s^2) so the commanded thrust stays positive");
  if (auto c = n.optional("max_tilt"); c && g.max_tilt_rad >= 1.2)
    c->fail("must be below 1.2 rad (69 deg)");
}

void parse_attitude(const yaml::Node& n, AttitudeGains& g) {
  n.allow_keys({"kp_rp", "kp_yaw", "max_rate_rp", "max_rate_yaw"});
  read(n, "kp_rp", g.kp_rp_1_s, Bound::kNonNegative);
  read(n, "kp_yaw", g.kp_yaw_1_s, Bound::kNonNegative);
  read(n, "max_rate_rp", g.max_rate_rp_rad_s, Bound::kPositive);
  read(n, "max_rate_yaw", g.max_rate_yaw_rad_s, Bound::kPositive);
}

void parse_rate(const yaml::Node& n, RateGains& g) {
  n.allow_keys({"kp_rp", "ki_rp", "kd_rp", "kp_yaw", "ki_yaw", "kd_yaw", "i_max_rp", "i_max_yaw",
                "d_cutoff"});
  read(n, "kp_rp", g.kp_rp_1_s, Bound::kNonNegative);
  read(n, "ki_rp", g.ki_rp_1_s2, Bound::kNonNegative);
  read(n, "kd_rp", g.kd_rp, Bound::kNonNegative);
  read(n, "kp_yaw", g.kp_yaw_1_s, Bound::kNonNegative);
  read(n, "ki_yaw", g.ki_yaw_1_s2, Bound::kNonNegative);
  read(n, "kd_yaw", g.kd_yaw, Bound::kNonNegative);
  read(n, "i_max_rp", g.i_max_rp_rad_s2, Bound::kNonNegative);
  read(n, "i_max_yaw", g.i_max_yaw_rad_s2, Bound::kNonNegative);
  read(n, "d_cutoff", g.d_cutoff_hz, Bound::kPositive);
}

}  // namespace

ControlParams parse_control_params(const yaml::Node& section) {
  ControlParams p;
  // An empty `control:` is YAML null: every default applies.
  if (section.raw().IsNull()) return p;
  section.allow_keys({"estimator", "mocap_reset", "estimator_time_constant",
                      "estimator_bias_time_constant", "neighbor_timeout", "local_plan_acceleration",
                      "land_delay", "auto_land", "takeoff_speed", "land_speed", "failsafe_descent",
                      "hold_tolerance", "land_detect", "position", "velocity", "attitude", "rate"});
  if (auto e = section.optional("estimator")) {
    const std::string s = e->as<std::string>();
    if (s == "derivative_filter") {
      p.estimator = EstimatorKind::kDerivativeFilter;
    } else if (s == "latency_compensated") {
      p.estimator = EstimatorKind::kLatencyCompensated;
    } else {
      e->fail("unknown estimator '" + s + "' (allowed: derivative_filter, latency_compensated)");
    }
  }
  read(section, "mocap_reset", p.mocap_reset_s, Bound::kPositive);
  read(section, "estimator_time_constant", p.estimator_time_constant_s, Bound::kPositive);
  read(section, "estimator_bias_time_constant", p.estimator_bias_time_constant_s, Bound::kPositive);
  read(section, "neighbor_timeout", p.neighbor_timeout_s, Bound::kPositive);
  read(section, "local_plan_acceleration", p.local_plan_acceleration);
  read(section, "land_delay", p.land_delay_s, Bound::kNonNegative);
  read(section, "auto_land", p.auto_land);
  read(section, "takeoff_speed", p.takeoff_speed_m_s, Bound::kPositive);
  read(section, "land_speed", p.land_speed_m_s, Bound::kPositive);
  read(section, "failsafe_descent", p.failsafe_descent_m_s, Bound::kPositive);
  read(section, "hold_tolerance", p.hold_tolerance_m, Bound::kPositive);
  read(section, "land_detect", p.land_detect_s, Bound::kPositive);
  if (auto n = section.optional("position")) parse_position(*n, p.position);
  if (auto n = section.optional("velocity")) parse_velocity(*n, p.velocity);
  if (auto n = section.optional("attitude")) parse_attitude(*n, p.attitude);
  if (auto n = section.optional("rate")) parse_rate(*n, p.rate);
  return p;
}

}  // namespace continuum
