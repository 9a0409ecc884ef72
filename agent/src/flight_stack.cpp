#include "continuum/agent/flight_stack.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace continuum::agent {

namespace {

double ramp(double t_s) { return vehicle::LandDetector::ramp(t_s); }

}  // namespace

FlightStack::FlightStack(int id, const TeamConfig& cfg)
    : cp_(cfg.control),
      mocap_loss_land_s_(cfg.faults.mocap_loss_land_s),
      altitude_m_(cfg.team.altitude_m),
      nominal_dt_s_(1.0 / cfg.sim.control_rate_hz),
      guidance_(id, cfg),
      autopilot_(cfg),
      land_(cfg.control.land_detect_s) {
  // The climb: the altitude in 2-D, each vehicle's own plan height in 3-D.
  altitude_m_ = guidance_.start_height_m();
  if (!guidance_.is_leader() && guidance_.follower_mode() == FollowerMode::kLocal)
    neighbors_.emplace(guidance_.weights(), cp_.neighbor_timeout_s);
  status_.mocap_age_s = std::numeric_limits<double>::infinity();
}

void FlightStack::on_mocap(const MocapSample& s) { autopilot_.on_mocap(s); }

void FlightStack::on_attitude(const AttitudeEstimate& a) { autopilot_.on_attitude(a); }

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

void FlightStack::start_takeoff(double t_s, const vehicle::StateEstimate& est) {
  const Vec3 target = est.position_m + Vec3(0.0, 0.0, altitude_m_);
  const double T = Quintic::duration_for_peak_speed(altitude_m_, cp_.takeoff_speed_m_s);
  takeoff_profile_ = Quintic(est.position_m, target, std::max(T, 1e-3));
  takeoff_t0_s_ = t_s;
  takeoff_started_ = true;
  autopilot_.reset_controllers();
}

void FlightStack::enter_mode(FlightMode m, double t_s, const vehicle::StateEstimate& est) {
  entered_ = m;
  land_.reset();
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
      autopilot_.reset_controllers();
      break;
    case FlightMode::kIdle:
    case FlightMode::kMission:
    case FlightMode::kFailsafe:
      break;
  }
}

bool FlightStack::touchdown(double t_s, double dt_s, const vehicle::StateEstimate& est,
                            double descent_m_s) {
  return land_.update(mocap_age_s_ <= cp_.mocap_reset_s, t_s - modes_.mode_since_s(), dt_s,
                      est.velocity_m_s.z(), descent_m_s);
}

vehicle::PositionSetpoint FlightStack::mission_setpoint(double t_s, bool* fallback, Vec3* global) {
  const double tau = frozen_tau_s_ ? *frozen_tau_s_ : t_s - t0_s_.value_or(t_s);
  status_.plan_time_s = tau;
  vehicle::PositionSetpoint g = guidance_.global(tau);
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
  vehicle::PositionSetpoint sp;
  sp.position_m = local->position_m;
  sp.velocity_m_s = local->velocity_m_s;
  if (guidance_.dimension() == 2) {
    sp.position_m.z() = altitude_m_;
    sp.velocity_m_s.z() = 0.0;
  }
  // The neighbours' accelerations are not published; the plan's is what they
  // are all flying, and without it the followers' mutual lag compounds.
  if (cp_.local_plan_acceleration) sp.acceleration_m_s2 = g.acceleration_m_s2;
  return sp;
}

double FlightStack::step_dt(double t_s) {
  const double dt = last_t_s_ ? std::clamp(t_s - *last_t_s_, 0.0, 0.1) : nominal_dt_s_;
  last_t_s_ = t_s;
  return dt;
}

MotorCommand FlightStack::update(double t_s, const ImuSample& imu) {
  const double dt = step_dt(t_s);
  const vehicle::StateEstimate est = autopilot_.sense(t_s, imu);
  const vehicle::VehicleSetpoint sp = decide(t_s, dt, est, autopilot_.mocap_age_s(t_s));
  const MotorCommand cmd = autopilot_.actuate(sp);
  status_.mocap_gaps = autopilot_.estimator().gaps();
  status_.motors_saturated = autopilot_.saturated();
  return cmd;
}

vehicle::VehicleSetpoint FlightStack::update(double t_s, const vehicle::Odometry& odometry) {
  const double dt = step_dt(t_s);
  vehicle::StateEstimate est;
  est.position_m = odometry.position_m;
  est.velocity_m_s = odometry.velocity_m_s;
  est.valid = odometry.valid;
  const vehicle::VehicleSetpoint sp = decide(t_s, dt, est, t_s - odometry.last_fix_stamp_s);
  status_.mocap_gaps = odometry.mocap_gaps;
  status_.motors_saturated = odometry.saturated;
  return sp;
}

vehicle::VehicleSetpoint FlightStack::decide(double t_s, double dt,
                                             const vehicle::StateEstimate& est, double mocap_age) {
  mocap_age_s_ = mocap_age;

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
      if (takeoff_started_ && t_s - takeoff_t0_s_ >= takeoff_profile_.T) {
        const bool settled = (est.position_m - takeoff_profile_.pf).norm() <= cp_.hold_tolerance_m;
        // The plan starts at t0 for the whole team, at rest at each vehicle's
        // hold point, so the take-off's setpoint and the plan's first one
        // coincide: a vehicle the wind holds beyond the tolerance joins on
        // time, since waiting would only leave it behind a plan (and
        // in-neighbours) that move on without it.
        const bool plan_due = modes_.mission_pending() && t0_s_ && t_s >= *t0_s_;
        in.takeoff_complete = settled || plan_due;
      }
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
              (1.5 * altitude_m_ + 0.5) / cp_.failsafe_descent_m_s + vehicle::LandDetector::kRamp_s)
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
  vehicle::PositionSetpoint sp;
  sp.position_m = est.position_m;
  Vec3 global = est.position_m;
  bool fallback = false;
  vehicle::VehicleSetpoint out;
  out.stamp_s = t_s;
  out.armed = true;
  status_.plan_time_s = 0.0;

  switch (mode) {
    case FlightMode::kIdle:
    case FlightMode::kLanded:
      out.armed = false;
      break;
    case FlightMode::kTakeoff:
      if (!takeoff_started_) {
        out.armed = false;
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
    // Vertical velocity only; without a fix the autopilot descends open loop.
    out.velocity_m_s.z() = -cp_.failsafe_descent_m_s * ramp(in_mode_s);
  } else if (out.armed) {
    out.position_m = sp.position_m;
    // The autopilot's own altitude, so the landing is velocity-controlled in z.
    if (mode == FlightMode::kLand) out.position_m.z() = vehicle::kNaN;
    out.velocity_m_s = sp.velocity_m_s;
    out.acceleration_m_s2 = sp.acceleration_m_s2;
  }

  status_.stamp_s = t_s;
  status_.mode = mode;
  status_.position_m = est.position_m;
  status_.velocity_m_s = est.velocity_m_s;
  status_.desired_position_m = sp.position_m;
  status_.global_desired_m = global;
  status_.stale_neighbor_events = neighbors_ ? neighbors_->stale_events() : 0;
  status_.using_fallback = fallback;
  status_.mocap_age_s = mocap_age;
  return out;
}

}  // namespace continuum::agent
