// PX4's side of the px4 vehicle interface, DDS-free (docs/px4.md): the
// command, result and state numbers of PX4's VehicleCommand, VehicleCommandAck
// and VehicleStatus, and the one place where frames and units are converted
// between the team's world (ENU, body FLU, float64 seconds) and PX4's (NED,
// body FRD, float32, microsecond stamps). The agent and the simulator both
// convert here; the formation mathematics never leaves ENU.
#pragma once

#include <array>
#include <cstdint>

#include "continuum/types.hpp"
#include "continuum/vehicle/autopilot.hpp"

namespace continuum::vehicle::px4 {

// VehicleCommand.msg
inline constexpr std::uint32_t kCmdNavLand = 21;
inline constexpr std::uint32_t kCmdDoSetMode = 176;
inline constexpr std::uint32_t kCmdArmDisarm = 400;
/// DO_SET_MODE's param1 (MAV_MODE_FLAG_CUSTOM_MODE_ENABLED) and param2 (PX4's
/// custom main mode OFFBOARD).
inline constexpr float kModeCustom = 1.0f;
inline constexpr float kMainModeOffboard = 6.0f;

/// VehicleCommandAck.msg's VEHICLE_CMD_RESULT_*.
enum class Result : std::uint8_t {
  kAccepted = 0,
  kTemporarilyRejected = 1,
  kDenied = 2,
  kUnsupported = 3,
  kFailed = 4,
  kInProgress = 5,
  kCancelled = 6,
};
const char* to_string(Result r);  ///< "accepted", "denied", ...

// VehicleStatus.msg
inline constexpr std::uint8_t kArmingStateDisarmed = 1;
inline constexpr std::uint8_t kArmingStateArmed = 2;
inline constexpr std::uint8_t kNavStateAutoLoiter = 4;
inline constexpr std::uint8_t kNavStateOffboard = 14;
inline constexpr std::uint8_t kNavStateAutoLand = 18;
/// VehicleOdometry.msg's POSE_FRAME_NED and VELOCITY_FRAME_NED.
inline constexpr std::uint8_t kFrameNed = 1;

/// One VehicleCommand, as the agent sends it and the vehicle reads it.
struct Command {
  std::uint32_t command = 0;
  float param1 = 0.0f;
  float param2 = 0.0f;
  friend bool operator==(const Command&, const Command&) = default;
};
struct Ack {
  std::uint32_t command = 0;
  Result result = Result::kAccepted;
};
/// What the agent reads of VehicleStatus.
struct Status {
  bool armed = false;
  std::uint8_t nav_state = 0;
};

/// A world vector ENU <-> NED (the map is its own inverse).
Vec3 enu_to_ned(const Vec3& v);
Vec3 ned_to_enu(const Vec3& v);
/// A body vector FLU <-> FRD (its own inverse too).
Vec3 flu_to_frd(const Vec3& v);
Vec3 frd_to_flu(const Vec3& v);
/// The attitude body FLU -> world ENU as body FRD -> world NED, and back.
Quat enu_flu_to_ned_frd(const Quat& q);
Quat ned_frd_to_enu_flu(const Quat& q);
/// Heading about ENU's up (from east, counter-clockwise) <-> about NED's down
/// (from north, clockwise), wrapped to [-pi, pi).
double yaw_enu_to_ned(double yaw_rad);
double yaw_ned_to_enu(double yaw_rad);

/// Simulated or wall seconds <-> PX4's microsecond stamps.
std::uint64_t to_us(double t_s);
double from_us(std::uint64_t t_us);
/// Lockstep: the stamp of control tick k, and back: PX4's TrajectorySetpoint
/// carries no tick, so the stamp of the odometry it answers names it.
std::uint64_t tick_stamp_us(std::uint64_t tick, double control_rate_hz);
std::uint64_t tick_of_stamp(std::uint64_t stamp_us, double control_rate_hz);

/// VehicleOdometry's fields (NED, FRD, float32).
struct Odometry {
  std::uint64_t timestamp_us = 0;
  std::uint64_t timestamp_sample_us = 0;
  std::array<float, 3> position{};
  std::array<float, 4> q{};  ///< w, x, y, z: body FRD -> NED
  std::array<float, 3> velocity{};
  std::array<float, 3> angular_velocity{};  ///< body FRD
};
/// The autopilot's odometry at stamp_us; an estimate without a fix is all NaN
/// (PX4's "invalid"), sampled at the newest fix.
Odometry to_px4(const vehicle::Odometry& o, std::uint64_t stamp_us);
/// Back to the team's frames; valid when position and attitude are finite.
vehicle::Odometry from_px4(const Odometry& o);

/// TrajectorySetpoint's fields (NED, float32; NaN: not controlled).
struct Setpoint {
  std::uint64_t timestamp_us = 0;
  std::array<float, 3> position{};
  std::array<float, 3> velocity{};
  std::array<float, 3> acceleration{};
  float yaw = 0.0f;
  float yawspeed = 0.0f;
};
Setpoint to_px4(const VehicleSetpoint& sp, std::uint64_t stamp_us);
/// Back to ENU; `armed` is PX4's arming state (not in the setpoint).
VehicleSetpoint from_px4(const Setpoint& sp, bool armed);

}  // namespace continuum::vehicle::px4
