// Parameters of the onboard flight stack: estimator choice, guidance, gains.
// YAML keys (section `control`) carry no units; the unit of each is given here
// and in docs/flight_stack.md, which also says how the defaults were tuned.
#pragma once

#include "continuum/yaml_node.hpp"

namespace continuum {

enum class EstimatorKind {
  kDerivativeFilter,    ///< the paper's: latest mocap position, derivative-filter velocity
  kLatencyCompensated,  ///< IMU prediction from the mocap stamp to now, corrected per sample
};

const char* to_string(EstimatorKind k);

/// Position loop (`control.position`): velocity command = feed-forward +
/// ArduPilot's square-root controller of the error: kp * error near the
/// setpoint, sqrt(2 accel (|error| - accel / (2 kp^2))) beyond accel / kp^2, so
/// a large error asks for a deceleration the vehicle can follow.
struct PositionGains {
  double kp_xy_1_s = 1.0;         ///< key kp_xy (1/s)
  double kp_z_1_s = 1.5;          ///< key kp_z (1/s)
  double accel_xy_m_s2 = 2.0;     ///< key accel_xy (m/s^2)
  double accel_z_m_s2 = 2.0;      ///< key accel_z (m/s^2)
  double max_speed_xy_m_s = 2.0;  ///< key max_speed_xy (m/s), limit on the velocity command
  double max_speed_z_m_s = 1.0;   ///< key max_speed_z (m/s)
};

/// Velocity loop (`control.velocity`): acceleration command from the velocity error.
struct VelocityGains {
  double kp_xy_1_s = 2.0;            ///< key kp_xy (1/s)
  double ki_xy_1_s2 = 1.0;           ///< key ki_xy (1/s^2)
  double kd_xy = 0.5;                ///< key kd_xy (dimensionless: m/s^2 per m/s^2)
  double kp_z_1_s = 4.0;             ///< key kp_z (1/s)
  double ki_z_1_s2 = 2.0;            ///< key ki_z (1/s^2)
  double kd_z = 0.0;                 ///< key kd_z (dimensionless)
  double i_max_xy_m_s2 = 1.0;        ///< key i_max_xy (m/s^2), integrator bound per axis
  double i_max_z_m_s2 = 2.0;         ///< key i_max_z (m/s^2)
  double max_accel_xy_m_s2 = 5.0;    ///< key max_accel_xy (m/s^2), horizontal command bound
  double max_accel_up_m_s2 = 5.0;    ///< key max_accel_up (m/s^2)
  double max_accel_down_m_s2 = 4.0;  ///< key max_accel_down (m/s^2), below g so thrust stays > 0
  double max_tilt_rad = 0.6;         ///< key max_tilt (rad), bound on the thrust vector's tilt
  bool drag_compensation = false;    ///< key drag_compensation: add the nominal drag to the command
};

/// Attitude loop (`control.attitude`): body-rate command from the quaternion error.
struct AttitudeGains {
  double kp_rp_1_s = 7.0;           ///< key kp_rp (1/s), roll and pitch
  double kp_yaw_1_s = 3.0;          ///< key kp_yaw (1/s)
  double max_rate_rp_rad_s = 3.5;   ///< key max_rate_rp (rad/s)
  double max_rate_yaw_rad_s = 1.5;  ///< key max_rate_yaw (rad/s)
};

/// Body-rate loop (`control.rate`): angular-acceleration command, times the
/// nominal inertia plus the gyroscopic term, gives the torque.
struct RateGains {
  double kp_rp_1_s = 16.0;        ///< key kp_rp (1/s)
  double ki_rp_1_s2 = 8.0;        ///< key ki_rp (1/s^2)
  double kd_rp = 0.15;            ///< key kd_rp (dimensionless)
  double kp_yaw_1_s = 8.0;        ///< key kp_yaw (1/s)
  double ki_yaw_1_s2 = 2.0;       ///< key ki_yaw (1/s^2)
  double kd_yaw = 0.0;            ///< key kd_yaw (dimensionless)
  double i_max_rp_rad_s2 = 5.0;   ///< key i_max_rp (rad/s^2)
  double i_max_yaw_rad_s2 = 2.0;  ///< key i_max_yaw (rad/s^2)
  double d_cutoff_hz = 30.0;      ///< key d_cutoff (Hz), low-pass on the derivative term
};

struct ControlParams {
  EstimatorKind estimator = EstimatorKind::kDerivativeFilter;  ///< key estimator
  /// key mocap_reset (s): a mocap gap longer than this restarts the
  /// derivative filter instead of bridging it, and the fix counts as lost
  /// (failsafe descends open loop, the land detector waits).
  double mocap_reset_s = 0.1;
  /// key estimator_time_constant (s): the latency-compensated estimator's
  /// position/velocity correction (double pole at exp(-dt/tau) per sample).
  double estimator_time_constant_s = 0.1;
  /// key estimator_bias_time_constant (s): its acceleration-bias state. A
  /// slower bias is smoother but measured worse in closed loop (the bias also
  /// absorbs the attitude estimate's error); docs/flight_stack.md.
  double estimator_bias_time_constant_s = 0.1;

  double neighbor_timeout_s = 0.25;  ///< key neighbor_timeout (s): older neighbour state is stale
  /// key local_plan_acceleration: a local-mode follower adds its plan
  /// acceleration (d^2/dt^2 r_i,HT) as feed-forward to the local setpoint
  /// sum_j w_ij r_j (velocity feed-forward sum_j w_ij v_j either way). False
  /// flies the bare local law; docs/flight_stack.md measures both.
  bool local_plan_acceleration = true;
  double land_delay_s = 2.0;  ///< key land_delay (s): hold after the plan ends, then land
  bool auto_land = true;      ///< key auto_land: land after land_delay

  double takeoff_speed_m_s = 0.5;     ///< key takeoff_speed (m/s), peak climb rate of the profile
  double land_speed_m_s = 0.3;        ///< key land_speed (m/s)
  double failsafe_descent_m_s = 0.2;  ///< key failsafe_descent (m/s)
  double hold_tolerance_m = 0.1;      ///< key hold_tolerance (m): take-off done within this
  double land_detect_s = 0.5;         ///< key land_detect (s): still for this long = landed

  PositionGains position;  ///< key position
  VelocityGains velocity;  ///< key velocity
  AttitudeGains attitude;  ///< key attitude
  RateGains rate;          ///< key rate
};

/// Reads the `control` section. Fields absent keep their defaults; unknown keys
/// and bad values throw ConfigError.
ControlParams parse_control_params(const yaml::Node& section);

}  // namespace continuum
