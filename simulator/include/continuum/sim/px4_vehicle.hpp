// What a simulated PX4 vehicle decides about offboard control
// (vehicle.interface = px4, docs/px4.md), DDS-free and handed simulated times:
// offboard mode only with the proof-of-life stream (an OffboardControlMode
// within COM_OF_LOSS_T, here vehicle.setpoint_timeout), arming only in
// offboard mode (or denied, vehicle.px4.deny_arming), disarming only on the
// ground; while armed in offboard, setpoints reach the autopilot; without the
// stream for COM_OF_LOSS_T, or on an injected mode switch
// (vehicle.px4.leave_offboard), the vehicle leaves offboard and the
// autopilot's own loss rule holds, then lands (vehicle::Autopilot::fly);
// VEHICLE_CMD_NAV_LAND lands the same way. VehicleStatus's arming and
// navigation state follow.
#pragma once

#include <cstdint>
#include <optional>

#include "continuum/config.hpp"
#include "continuum/vehicle/autopilot.hpp"
#include "continuum/vehicle/px4_surface.hpp"

namespace continuum::sim {

class Px4Vehicle {
 public:
  /// leave_offboard_at_s: when the injected mode switch happens (none: never).
  Px4Vehicle(const VehicleInterfaceParams& p, bool deny_arming,
             std::optional<double> leave_offboard_at_s);

  /// An OffboardControlMode received at t_s; `controls_position`: its
  /// position or velocity flag (the setpoints this vehicle flies).
  void on_control_mode(double t_s, bool controls_position);
  /// A VehicleCommand received at t_s; `on_ground`: the autopilot is
  /// disarmed or landed. Returns the result its VehicleCommandAck carries.
  vehicle::px4::Result on_command(const vehicle::px4::Command& c, double t_s, bool on_ground);
  /// Each control tick: the offboard-loss rule, the injected switch, and the
  /// autopilot's failsafe state (a descent is AUTO_LAND; its touchdown disarms).
  void tick(double t_s, vehicle::Autopilot::Failsafe autopilot_failsafe);

  /// Setpoints received now reach the autopilot.
  bool takes_setpoints() const { return armed_ && nav_state_ == vehicle::px4::kNavStateOffboard; }
  bool armed() const { return armed_; }
  std::uint8_t nav_state() const { return nav_state_; }
  /// Armed once and disarmed since: the vehicle's flight is over.
  bool done() const { return flown_ && !armed_; }
  /// Why the vehicle left offboard, once (for the simulator's stderr).
  std::optional<const char*> take_mode_line();

 private:
  bool stream_alive(double t_s) const {
    return last_mode_s_ && t_s - *last_mode_s_ <= loss_timeout_s_;
  }
  void leave_offboard(const char* why);

  double loss_timeout_s_;
  bool deny_arming_;
  std::optional<double> leave_at_s_;
  std::optional<double> last_mode_s_;
  bool armed_ = false;
  bool flown_ = false;
  std::uint8_t nav_state_ = 2;  ///< NAVIGATION_STATE_POSCTL: PX4's default mode on the ground
  const char* mode_line_ = nullptr;
};

}  // namespace continuum::sim
