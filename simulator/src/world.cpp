#include "continuum/sim/world.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace continuum::sim {

namespace {

double tilt_rad(const Quat& q) {
  const double c = (q.normalized() * Vec3::UnitZ()).z();
  return std::acos(std::clamp(c, -1.0, 1.0));
}

}  // namespace

World::World(const SimulationParams& params,
             const std::vector<std::pair<int, Vec3>>& initial_positions_m)
    : params_((validate_simulation_params(params), params)),
      substeps_(static_cast<int>(std::lround(params.physics_rate_hz / params.control_rate_hz))),
      body_(params.vehicle.mass_kg, params.vehicle.inertia_kg_m2),
      motor_(params.vehicle),
      ground_(params.ground),
      vehicle_contact_(params.contact),
      gravity_(0.0, 0.0, -params.gravity_m_s2) {
  const double rate = params_.control_rate_hz;
  const std::uint64_t seed = params_.seed;
  vehicles_.reserve(initial_positions_m.size());
  for (const auto& [id, pos] : initial_positions_m) {
    if (index_.count(id))
      throw std::invalid_argument("World: duplicate vehicle id " + std::to_string(id));
    if (!pos.allFinite()) throw std::invalid_argument("World: non-finite initial position");
    index_[id] = vehicles_.size();
    ids_.push_back(id);
    vehicles_.push_back(Vehicle{
        id,
        RigidBodyState{},
        {},
        {},
        MotorCommand{},
        GroundContact::Anchors{},
        Vec3::Zero(),
        WindModel(params_.wind, params_.turbulence, stream_seed(seed, id, Stream::kTurbulence)),
        MocapChannel(params_.mocap, stream_seed(seed, id, Stream::kMocapNoise),
                     stream_seed(seed, id, Stream::kMocapLoss)),
        ImuModel(params_.imu, rate, stream_seed(seed, id, Stream::kImu)),
        AttitudeEstimateModel(params_.attitude, rate, stream_seed(seed, id, Stream::kAttitude)),
        VehicleTruth{},
        SensorFrame{}});
    Vehicle& v = vehicles_.back();
    v.state.position_m = pos;
    if (pos.z() <= 0.0)
      v.state.position_m.z() = ground_.rest_height_m(body_.mass_kg(), params_.gravity_m_s2);
    ground_.update_anchors(v.state, v.anchors);
    v.truth.id = id;
    v.truth.on_ground = ground_.touching(v.state);
    v.mocap.measure(v.state.position_m, v.state.attitude);  // sample k = 0 at t = 0
  }
  for (Vehicle& v : vehicles_) {
    refresh_truth(v);
    sample_sensors(v);
  }
}

World::Vehicle& World::vehicle(int id) {
  auto it = index_.find(id);
  if (it == index_.end())
    throw std::out_of_range("World: unknown vehicle id " + std::to_string(id));
  return vehicles_[it->second];
}

const World::Vehicle& World::vehicle(int id) const {
  auto it = index_.find(id);
  if (it == index_.end())
    throw std::out_of_range("World: unknown vehicle id " + std::to_string(id));
  return vehicles_[it->second];
}

void World::set_command(int id, const MotorCommand& cmd) {
  Vehicle& v = vehicle(id);
  for (double u : cmd.throttle)
    if (!std::isfinite(u))
      throw std::invalid_argument("World: non-finite throttle for vehicle " + std::to_string(id));
  v.command = cmd;
}

void World::stop_motors(int id) { vehicle(id).truth.motors_stopped = true; }

void World::cut_mocap(int id) { vehicle(id).mocap.cut(); }

const SensorFrame& World::sensors(int id) const { return vehicle(id).frame; }
const VehicleTruth& World::truth(int id) const { return vehicle(id).truth; }

Wrench World::load(const Vehicle& v, const RigidBodyState& s, double t_offset_s) const {
  const MotorSpeeds w = motor_.speeds_after(v.motor_speed, v.target_speed, t_offset_s);
  const Quat q = s.attitude.normalized();
  const Vec3 air_body = q.conjugate() * (s.velocity_m_s - v.truth.wind_m_s);
  const Vec3 f_body = motor_.force_body_N(w) - params_.vehicle.drag_N_s_m.cwiseProduct(air_body);
  Wrench out = ground_.wrench(s, v.anchors);
  out.force_world_N += q * f_body + body_.mass_kg() * gravity_ + v.contact_force_N;
  out.torque_body_Nm += motor_.torque_body_Nm(w);
  return out;
}

void World::physics_substep(std::uint64_t substep_index) {
  const double h = physics_step_s();
  const double t0 = static_cast<double>(substep_index) / params_.physics_rate_hz;
  const double t1 = static_cast<double>(substep_index + 1) / params_.physics_rate_hz;

  // Inter-vehicle forces are held over the step: the contact spring is soft
  // compared with the step, and it keeps each vehicle's RK4 independent.
  if (vehicles_.size() > 1) {
    bodies_scratch_.clear();
    for (const Vehicle& v : vehicles_)
      bodies_scratch_.push_back(
          {v.id, v.state.position_m, v.state.velocity_m_s, params_.vehicle.radius_m});
    vehicle_contact_.update(t0, bodies_scratch_, forces_scratch_, contacts_);
    for (std::size_t i = 0; i < vehicles_.size(); ++i)
      vehicles_[i].contact_force_N = forces_scratch_[i];
  }

  for (Vehicle& v : vehicles_) {
    const RigidBodyState before = v.state;
    v.state = body_.step_rk4(before, h,
                             [&](const RigidBodyState& s, double dt) { return load(v, s, dt); });
    v.motor_speed = motor_.speeds_after(v.motor_speed, v.target_speed, h);
    ground_.update_anchors(v.state, v.anchors);

    const bool touching = ground_.touching(v.state);
    if (touching && !v.truth.crashed) {
      const bool hard =
          !v.truth.on_ground && -v.state.velocity_m_s.z() > params_.ground.crash_speed_m_s;
      const bool tipped = tilt_rad(v.state.attitude) > params_.ground.crash_tilt_rad;
      if (hard || tipped) {
        v.truth.crashed = true;
        contacts_.push_back({t1, v.id, -1, v.state.velocity_m_s.norm()});
        if (params_.ground.crash_stops_motors) {
          v.truth.motors_stopped = true;
          v.target_speed.fill(0.0);
        }
      }
    }
    v.truth.on_ground = touching;

    // Mocap samples whose measurement time falls in (t0, t1]: the pose there
    // is interpolated between the two physics states (error O(h^2)).
    constexpr double kSlack_s = 1e-12;
    for (double tm = v.mocap.next_measurement_time_s(); tm <= t1 + kSlack_s;
         tm = v.mocap.next_measurement_time_s()) {
      const double f = std::clamp((tm - t0) / h, 0.0, 1.0);
      const Vec3 p = before.position_m + f * (v.state.position_m - before.position_m);
      v.mocap.measure(p, before.attitude.slerp(f, v.state.attitude));
    }
  }
}

void World::step() {
  const double period = control_period_s();
  for (Vehicle& v : vehicles_) {
    for (int i = 0; i < kNumMotors; ++i)
      v.target_speed[i] =
          v.truth.motors_stopped ? 0.0 : motor_.target_speed_rad_s(v.command.throttle[i]);
  }
  const std::uint64_t first = tick_ * static_cast<std::uint64_t>(substeps_);
  for (int s = 0; s < substeps_; ++s) physics_substep(first + static_cast<std::uint64_t>(s));
  ++tick_;
  for (Vehicle& v : vehicles_) {
    // The air seen during the next period is drawn now and held over it.
    v.wind.advance(period);
    refresh_truth(v);
    sample_sensors(v);
  }
}

void World::refresh_truth(Vehicle& v) const {
  VehicleTruth& t = v.truth;
  t.position_m = v.state.position_m;
  t.velocity_m_s = v.state.velocity_m_s;
  t.attitude = v.state.attitude;
  t.rate_rad_s = v.state.rate_rad_s;
  t.motor_speed_rad_s = v.motor_speed;
  t.wind_m_s = v.wind.velocity_m_s();
  // Specific force: everything but gravity, at the state the sensors see.
  const Wrench w = load(v, v.state, 0.0);
  const Vec3 non_gravity = w.force_world_N - body_.mass_kg() * gravity_;
  t.specific_force_m_s2 = v.state.attitude.conjugate() * non_gravity / body_.mass_kg();
}

void World::sample_sensors(Vehicle& v) {
  SensorFrame& f = v.frame;
  f.tick = tick_;
  f.time_s = time_s();
  f.imu = v.imu.sample(f.time_s, v.state.rate_rad_s, v.truth.specific_force_m_s2);
  f.attitude = v.attitude.sample(f.time_s, v.state.attitude, v.state.rate_rad_s);
  f.mocap.clear();
  v.mocap.deliver(f.time_s, f.mocap);
  f.mocap_lost_total = v.mocap.lost_total();
}

}  // namespace continuum::sim
