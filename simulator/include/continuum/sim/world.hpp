// The simulated world: every vehicle's rigid body, motors, ground contact,
// wind and sensors, advanced in lockstep one control period at a time.
// Deterministic given SimulationParams::seed: each vehicle's random streams
// are derived from (seed, vehicle id, stream), never from its position in
// the list, so adding a vehicle does not change another's draws.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include "continuum/sim/ground.hpp"
#include "continuum/sim/imu.hpp"
#include "continuum/sim/mocap.hpp"
#include "continuum/sim/motor.hpp"
#include "continuum/sim/rigid_body.hpp"
#include "continuum/sim/vehicle_contact.hpp"
#include "continuum/sim/wind.hpp"
#include "continuum/sim_params.hpp"

namespace continuum::sim {

struct VehicleTruth {
  int id = 0;
  Vec3 position_m = Vec3::Zero();  ///< reference point (= centre of mass), world
  Vec3 velocity_m_s = Vec3::Zero();
  Quat attitude = Quat::Identity();  ///< body -> world
  Vec3 rate_rad_s = Vec3::Zero();    ///< body axes
  std::array<double, kNumMotors> motor_speed_rad_s{};
  bool on_ground = false;  ///< a foot touches the ground
  bool crashed = false;
  bool motors_stopped = false;
  Vec3 specific_force_m_s2 = Vec3::Zero();  ///< body axes, what a perfect accelerometer reads
  Vec3 wind_m_s = Vec3::Zero();             ///< air velocity at the vehicle this tick
};

struct SensorFrame {
  std::uint64_t tick = 0;
  double time_s = 0.0;
  ImuSample imu;
  AttitudeEstimate attitude;
  std::vector<MocapSample> mocap;      ///< delivered during this tick: usually 0 or 1
  std::uint64_t mocap_lost_total = 0;  ///< samples lost so far (counted when measured)
};

class World {
 public:
  /// Vehicles start level, at rest, motors off. z <= 0 starts a vehicle on the
  /// ground (its feet compressed by its weight, ~0.1 mm); z > 0 in the air.
  /// Throws std::invalid_argument on bad parameters or duplicate ids.
  World(const SimulationParams& params,
        const std::vector<std::pair<int, Vec3>>& initial_positions_m);

  std::uint64_t tick() const { return tick_; }
  double time_s() const { return static_cast<double>(tick_) / params_.control_rate_hz; }
  double control_period_s() const { return 1.0 / params_.control_rate_hz; }
  double physics_step_s() const { return 1.0 / params_.physics_rate_hz; }
  const std::vector<int>& ids() const { return ids_; }
  const SimulationParams& params() const { return params_; }

  /// Held until replaced; throttles are clamped to [0, 1]. Ignored once the
  /// vehicle's motors are stopped. Throws std::out_of_range on an unknown id,
  /// std::invalid_argument on a non-finite throttle.
  void set_command(int id, const MotorCommand& cmd);
  /// Its agent died: the motors spin down (for good) and the vehicle falls.
  void stop_motors(int id);
  /// Vehicle id's mocap link goes down for good (MocapChannel::cut).
  void cut_mocap(int id);
  /// Advances one control period, then computes the sensors of the new tick.
  void step();

  const SensorFrame& sensors(int id) const;  ///< for the current tick
  const VehicleTruth& truth(int id) const;
  /// Every contact episode so far, in time order (inter-vehicle and ground crashes).
  const std::vector<ContactEvent>& contacts() const { return contacts_; }

 private:
  struct Vehicle {
    int id;
    RigidBodyState state;
    MotorSpeeds motor_speed{};
    MotorSpeeds target_speed{};
    MotorCommand command;
    GroundContact::Anchors anchors;
    Vec3 contact_force_N = Vec3::Zero();
    WindModel wind;
    MocapChannel mocap;
    ImuModel imu;
    AttitudeEstimateModel attitude;
    VehicleTruth truth;
    SensorFrame frame;
  };

  Vehicle& vehicle(int id);
  const Vehicle& vehicle(int id) const;
  Wrench load(const Vehicle& v, const RigidBodyState& s, double t_offset_s) const;
  void physics_substep(std::uint64_t substep_index);
  void refresh_truth(Vehicle& v) const;
  void sample_sensors(Vehicle& v);

  SimulationParams params_;
  int substeps_;
  RigidBody body_;
  MotorModel motor_;
  GroundContact ground_;
  VehicleContactModel vehicle_contact_;
  Vec3 gravity_;
  std::vector<int> ids_;
  std::vector<Vehicle> vehicles_;
  std::map<int, std::size_t> index_;
  std::vector<ContactEvent> contacts_;
  std::vector<VehicleContactModel::Body> bodies_scratch_;
  std::vector<Vec3> forces_scratch_;
  std::uint64_t tick_ = 0;
};

}  // namespace continuum::sim
