#include "continuum/sim/px4_vehicle.hpp"

namespace continuum::sim {

namespace px4 = vehicle::px4;

namespace {
constexpr std::uint8_t kNavStatePosctl = 2;
}

Px4Vehicle::Px4Vehicle(const VehicleInterfaceParams& p, bool deny_arming,
                       std::optional<double> leave_offboard_at_s)
    : loss_timeout_s_(p.setpoint_timeout_s),
      deny_arming_(deny_arming),
      leave_at_s_(leave_offboard_at_s) {}

void Px4Vehicle::on_control_mode(double t_s, bool controls_position) {
  if (controls_position) last_mode_s_ = t_s;
}

px4::Result Px4Vehicle::on_command(const px4::Command& c, double t_s, bool on_ground) {
  switch (c.command) {
    case px4::kCmdDoSetMode:
      if (c.param1 != px4::kModeCustom || c.param2 != px4::kMainModeOffboard)
        return px4::Result::kUnsupported;
      if (nav_state_ == px4::kNavStateOffboard) return px4::Result::kAccepted;
      // A vehicle that left offboard in flight stays in its failsafe.
      if (armed_ || !stream_alive(t_s)) return px4::Result::kTemporarilyRejected;
      nav_state_ = px4::kNavStateOffboard;
      return px4::Result::kAccepted;
    case px4::kCmdArmDisarm:
      if (c.param1 == 1.0f) {
        if (deny_arming_) return px4::Result::kDenied;
        if (armed_) return px4::Result::kAccepted;
        if (nav_state_ != px4::kNavStateOffboard || !stream_alive(t_s))
          return px4::Result::kTemporarilyRejected;
        armed_ = flown_ = true;
        return px4::Result::kAccepted;
      }
      if (c.param1 == 0.0f) {
        if (!armed_) return px4::Result::kAccepted;
        if (!on_ground) return px4::Result::kDenied;
        armed_ = false;
        nav_state_ = kNavStatePosctl;
        return px4::Result::kAccepted;
      }
      return px4::Result::kDenied;
    case px4::kCmdNavLand:
      if (!armed_) return px4::Result::kDenied;
      leave_offboard("VEHICLE_CMD_NAV_LAND");
      nav_state_ = px4::kNavStateAutoLand;
      return px4::Result::kAccepted;
  }
  return px4::Result::kUnsupported;
}

void Px4Vehicle::leave_offboard(const char* why) {
  if (nav_state_ != px4::kNavStateOffboard) return;
  nav_state_ = px4::kNavStateAutoLoiter;
  mode_line_ = why;
}

void Px4Vehicle::tick(double t_s, vehicle::Autopilot::Failsafe autopilot_failsafe) {
  if (leave_at_s_ && t_s >= *leave_at_s_ && armed_) {
    leave_at_s_.reset();
    leave_offboard("a mode switch (vehicle.px4.leave_offboard)");
  }
  if (takes_setpoints() && !stream_alive(t_s))
    leave_offboard(
        "offboard loss: no OffboardControlMode for COM_OF_LOSS_T (vehicle.setpoint_timeout)");
  if (!armed_) return;
  if (autopilot_failsafe == vehicle::Autopilot::kDescending) nav_state_ = px4::kNavStateAutoLand;
  if (autopilot_failsafe == vehicle::Autopilot::kLanded) {
    // PX4's auto-disarm after a landing.
    armed_ = false;
    nav_state_ = px4::kNavStateAutoLand;
  }
}

std::optional<const char*> Px4Vehicle::take_mode_line() {
  if (!mode_line_) return std::nullopt;
  const char* l = mode_line_;
  mode_line_ = nullptr;
  return l;
}

}  // namespace continuum::sim
