#include "continuum/agent/flight_stack.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace continuum::agent {

namespace {

// Soft start of the landing / failsafe descent so the velocity loop is not
// stepped; also the time before the land detector may judge stillness.
constexpr double kDescentRampS = 0.5;

double ramp(double t_s) { return std::clamp(t_s / kDescentRampS, 0.0, 1.0); }

}  // namespace

FlightStack::FlightStack(int id, const TeamConfig& cfg)
    : cp_(cfg.control),
      mocap_loss_land_s_(cfg.faults.mocap_loss_land_s),
      vehicle_(cfg.sim.vehicle),
      altitude_m_(cfg.team.altitude_m),
      nominal_dt_s_(1.0 / cfg.sim.control_rate_hz),
      guidance_(id, cfg),
      estimator_(make_estimator(cfg.control, 1.0 / cfg.sim.mocap.rate_hz)),
      pos_(cfg.control.position, cfg.control.velocity, cfg.sim.vehicle),
      att_(cfg.control.attitude, cfg.control.rate, cfg.sim.vehicle),
      mixer_(cfg.sim.vehicle) {
  if (!guidance_.is_leader() && guidance_.follower_mode() == FollowerMode::kLocal)
    neighbors_.emplace(guidance_.weights(), cp_.neighbor_timeout_s);
  status_.mocap_age_s = std::numeric_limits<double>::infinity();
}

void FlightStack::on_mocap(const MocapSample& s) { estimator_->on_mocap(s); }

void FlightStack::on_attitude(const AttitudeEstimate& a) { attitude_ = a; }

void FlightStack::on_neighbor(const NeighborState& s) {
  if (neighbors_) neighbors_->update(s);
}

void FlightStack::on_neighbor_lost(int id) {
  if (neighbors_) neighbors_->drop(id);
}

void FlightStack::takeoff() {
  if (!modes_.command(Command::kTakeoff, last_t_s_.value_or(0.0))) ++status_.rejected_commands;
}

void FlightStack::start_mission(double t0_s) {
  if (modes_.command(Command::kStartMission, last_t_s_.value_or(0.0))) {
    t0_s_ = t0_s;
  } else {
    ++status_.rejected_commands;
  }
}

void FlightStack::land() {
  if (!modes_.command(Command::kLand, last_t_s_.value_or(0.0))) ++status_.rejected_commands;
}

void FlightStack::failsafe() {
  if (!modes_.command(Command::kFailsafe, last_t_s_.value_or(0.0))) ++status_.rejected_commands;
}

bool FlightStack::mission_complete() const {
  return modes_.mode() == FlightMode::kLanded && (flew_plan_ || abort_at_s_.has_value());
}

void FlightStack::abort_plan() {
  if (abort_at_s_) return;
  const double t = last_t_s_.value_or(0.0);
  abort_at_s_ = t;
  if (modes_.mode() == FlightMode::kMission && t0_s_) {
    frozen_tau_s_ = t - *t0_s_;
  } else if (modes_.mode() == FlightMode::kTakeoff || modes_.mode() == FlightMode::kHold) {
    land();
  }
}

void FlightStack::start_takeoff(double t_s, const StateEstimate& est) {
  const Vec3 target = est.position_m + Vec3(0.0, 0.0, altitude_m_);
  const double T = Quintic::duration_for_peak_speed(altitude_m_, cp_.takeoff_speed_m_s);
  takeoff_profile_ = Quintic(est.position_m, target, std::max(T, 1e-3));
  takeoff_t0_s_ = t_s;
  takeoff_started_ = true;
  pos_.reset();
  att_.reset();
}

void FlightStack::enter_mode(FlightMode m, double t_s, const StateEstimate& est) {
  entered_ = m;
  still_s_ = 0.0;
  switch (m) {
    case FlightMode::kTakeoff:
      // The climb starts from the first fix (start_takeoff); until then the
      // motors stay off.
      takeoff_started_ = false;
      plan_finished_ = false;
      flew_plan_ = false;
      if (est.valid) start_takeoff(t_s, est);
      break;
    case FlightMode::kHold:
      hold_point_ = takeoff_profile_.pf;
      break;
    case FlightMode::kLand:
      land_xy_ = status_.desired_position_m;
      break;
    case FlightMode::kLanded:
      flew_plan_ = plan_finished_;
      pos_.reset();
      att_.reset();
      break;
    case FlightMode::kIdle:
    case FlightMode::kMission:
    case FlightMode::kFailsafe:
      break;
  }
}

bool FlightStack::touchdown(double t_s, double dt_s, const StateEstimate& est, double descent_m_s) {
  // Judged only on a fresh fix: a held estimate looks still while falling.
  const bool fresh =
      estimator_->has_mocap() && t_s - estimator_->last_mocap_stamp_s() <= cp_.mocap_reset_s;
  if (!fresh || t_s - modes_.mode_since_s() < kDescentRampS) {
    still_s_ = 0.0;
    return false;
  }
  // Commanded down but not moving: the ground holds the vehicle.
  if (std::abs(est.velocity_m_s.z()) < 0.5 * descent_m_s) {
    still_s_ += dt_s;
  } else {
    still_s_ = 0.0;
  }
  return still_s_ >= cp_.land_detect_s;
}

PositionSetpoint FlightStack::mission_setpoint(double t_s, bool* fallback, Vec3* global) {
  const double tau = frozen_tau_s_ ? *frozen_tau_s_ : t_s - t0_s_.value_or(t_s);
  status_.plan_time_s = tau;
  PositionSetpoint g = guidance_.global(tau);
  if (frozen_tau_s_) {
    // Holding the formation: where the plan was, at rest.
    g.velocity_m_s.setZero();
    g.acceleration_m_s2.setZero();
  }
  *global = g.position_m;
  *fallback = false;
  if (tau < 0.0 || !neighbors_) return g;
  const auto local = neighbors_->local_desired(t_s);
  if (!local) {
    *fallback = true;
    return g;
  }
  PositionSetpoint sp;
  sp.position_m << local->position_m, altitude_m_;
  sp.velocity_m_s << local->velocity_m_s, 0.0;
  // The neighbours' accelerations are not published; the plan's is what they
  // are all flying, and without it the followers' mutual lag compounds.
  if (cp_.local_plan_acceleration) sp.acceleration_m_s2 = g.acceleration_m_s2;
  return sp;
}

MotorCommand FlightStack::update(double t_s, const ImuSample& imu) {
  const double dt = last_t_s_ ? std::clamp(t_s - *last_t_s_, 0.0, 0.1) : nominal_dt_s_;
  last_t_s_ = t_s;
  estimator_->on_imu(t_s, imu.accel_m_s2, attitude_.attitude);
  const StateEstimate est = estimator_->estimate(t_s);
  const double mocap_age = estimator_->has_mocap() ? t_s - estimator_->last_mocap_stamp_s()
                                                   : std::numeric_limits<double>::infinity();

  // Mocap lost for longer than the estimator can bridge: nothing tells the
  // vehicle where it is, so it stops flying the plan and comes down level.
  const FlightMode before = modes_.mode();
  const bool flying = (before == FlightMode::kTakeoff && takeoff_started_) ||
                      before == FlightMode::kHold || before == FlightMode::kMission ||
                      before == FlightMode::kLand;
  if (flying && mocap_age > mocap_loss_land_s_ && modes_.command(Command::kFailsafe, t_s))
    status_.mocap_lost = true;

  // Entry actions of modes that commands changed since the last tick.
  if (modes_.mode() != entered_) enter_mode(modes_.mode(), t_s, est);

  ModeInputs in;
  switch (modes_.mode()) {
    case FlightMode::kTakeoff:
      if (!takeoff_started_ && est.valid) start_takeoff(t_s, est);
      in.takeoff_complete = takeoff_started_ && t_s - takeoff_t0_s_ >= takeoff_profile_.T &&
                            (est.position_m - takeoff_profile_.pf).norm() <= cp_.hold_tolerance_m;
      break;
    case FlightMode::kMission:
      if (t0_s_) {
        const double tau = t_s - *t0_s_;
        if (tau >= guidance_.plan_duration_s()) plan_finished_ = true;
        in.mission_done = cp_.auto_land && tau >= guidance_.plan_duration_s() + cp_.land_delay_s;
        // Aborted: hold the frozen formation, then land with the team.
        if (abort_at_s_ && t_s >= *abort_at_s_ + kAbortHold_s) in.mission_done = true;
      }
      break;
    case FlightMode::kLand:
      in.touchdown = touchdown(t_s, dt, est, cp_.land_speed_m_s);
      break;
    case FlightMode::kFailsafe:
      in.touchdown = touchdown(t_s, dt, est, cp_.failsafe_descent_m_s);
      // Without a fix the land detector cannot see the ground: the open-loop
      // descent is declared landed once it has had time to come down from well
      // above the flight altitude (motors off rather than pushing forever).
      if (mocap_age > cp_.mocap_reset_s &&
          t_s - modes_.mode_since_s() >
              (1.5 * altitude_m_ + 0.5) / cp_.failsafe_descent_m_s + kDescentRampS)
        in.touchdown = true;
      break;
    case FlightMode::kIdle:
    case FlightMode::kHold:
    case FlightMode::kLanded:
      break;
  }
  modes_.step(t_s, in);
  if (modes_.mode() != entered_) enter_mode(modes_.mode(), t_s, est);

  const FlightMode mode = modes_.mode();
  const double in_mode_s = t_s - modes_.mode_since_s();
  const Quat& q = attitude_.attitude;
  PositionSetpoint sp;
  sp.position_m = est.position_m;
  Vec3 global = est.position_m;
  bool fallback = false;
  ThrustTarget target;
  bool motors_on = true;
  status_.plan_time_s = 0.0;

  switch (mode) {
    case FlightMode::kIdle:
    case FlightMode::kLanded:
      motors_on = false;
      break;
    case FlightMode::kTakeoff:
      if (!takeoff_started_) {
        motors_on = false;
        break;
      }
      sp.position_m = takeoff_profile_.position(t_s - takeoff_t0_s_);
      sp.velocity_m_s = takeoff_profile_.velocity(t_s - takeoff_t0_s_);
      sp.acceleration_m_s2 = takeoff_profile_.acceleration(t_s - takeoff_t0_s_);
      global = sp.position_m;
      break;
    case FlightMode::kHold:
      sp.position_m = hold_point_;
      global = sp.position_m;
      break;
    case FlightMode::kMission:
      sp = mission_setpoint(t_s, &fallback, &global);
      break;
    case FlightMode::kLand:
      // Horizontal hold, vertical velocity: the descent ends where the ground is.
      sp.position_m << land_xy_.head<2>(), est.position_m.z();
      sp.velocity_m_s.z() = -cp_.land_speed_m_s * ramp(in_mode_s);
      global = sp.position_m;
      break;
    case FlightMode::kFailsafe:
      global = est.position_m;
      break;
  }

  if (mode == FlightMode::kFailsafe) {
    if (mocap_age <= cp_.mocap_reset_s) {
      const Vec3 v_cmd(0.0, 0.0, -cp_.failsafe_descent_m_s * ramp(in_mode_s));
      const Vec3 a = pos_.update_velocity(v_cmd, Vec3::Zero(), est.velocity_m_s, dt,
                                          Eigen::Vector3<bool>(false, false, true));
      target = pos_.thrust_target(a, q);
    } else {
      // No fix: open loop, thrust short of the weight by the nominal drag at
      // the descent speed, so the nominal vehicle settles at that speed.
      target.thrust_N =
          vehicle_.mass_kg * kGravity_m_s2 - vehicle_.drag_N_s_m.z() * cp_.failsafe_descent_m_s;
      target.attitude = Quat::Identity();
    }
  } else if (motors_on) {
    const Vec3 a = pos_.update(sp, est.position_m, est.velocity_m_s, dt);
    target = pos_.thrust_target(a, q);
  }

  MotorCommand cmd;
  bool saturated = false;
  if (motors_on) {
    const Vec3 torque = att_.update(q, target.attitude, imu.gyro_rad_s, dt, last_saturated_);
    const Mixer::Result r = mixer_.mix(Wrench{target.thrust_N, torque});
    cmd = r.command;
    saturated = r.saturated;
  } else {
    pos_.reset();
    att_.reset();
  }
  last_saturated_ = saturated;

  status_.stamp_s = t_s;
  status_.mode = mode;
  status_.position_m = est.position_m;
  status_.velocity_m_s = est.velocity_m_s;
  status_.desired_position_m = sp.position_m;
  status_.global_desired_m = global;
  status_.mocap_gaps = estimator_->gaps();
  status_.stale_neighbor_events = neighbors_ ? neighbors_->stale_events() : 0;
  status_.using_fallback = fallback;
  status_.mocap_age_s = mocap_age;
  status_.motors_saturated = saturated;
  return cmd;
}

}  // namespace continuum::agent
