// The DEADLINE of each periodic stream, from the team configuration. Every
// writer and reader of a stream takes it from here, so that they match.
#pragma once

#include "continuum/config.hpp"

namespace continuum::dds {

/// DEADLINE (s, wall clock) of the states and the ground truth, both at
/// simulation.mocap.rate_hz (faults.deadline_periods of them).
inline double state_deadline_s(const TeamConfig& cfg) {
  return deadline_s(cfg.faults, cfg.sim.mocap.rate_hz);
}

/// DEADLINE (s) of the sensor frames and motor commands, at
/// simulation.control_rate: with --realtime only, 0 (none) in lockstep, where
/// a miss could only be counted and the per-sample deadline timers cost speed
/// (docs/topics.md).
inline double control_deadline_s(const TeamConfig& cfg, TimeMode mode) {
  return mode == TimeMode::kRealtime ? deadline_s(cfg.faults, cfg.sim.control_rate_hz) : 0.0;
}

/// DEADLINE (s) of the exchange between an agent and its vehicle: the motors
/// interface's sensor frames and commands (control_deadline_s), or the setpoint
/// interface's odometry and setpoints at the state rate, in real time only.
inline double vehicle_link_deadline_s(const TeamConfig& cfg, TimeMode mode) {
  if (cfg.vehicle.interface == VehicleInterface::kMotors) return control_deadline_s(cfg, mode);
  return mode == TimeMode::kRealtime ? state_deadline_s(cfg) : 0.0;
}

}  // namespace continuum::dds
