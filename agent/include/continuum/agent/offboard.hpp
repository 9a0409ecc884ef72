// The agent's side of PX4's offboard protocol (vehicle.interface = px4,
// docs/px4.md), DDS-free and handed its times: stream OffboardControlMode and
// setpoints, after vehicle.px4.stream_before_offboard ask for offboard mode
// (VEHICLE_CMD_DO_SET_MODE 176, param1 = 1, param2 = 6), then arm (400,
// param1 = 1), each command re-sent after vehicle.px4.ack_timeout without its
// VehicleCommandAck, at most vehicle.px4.command_attempts times; while flying,
// watch VehicleStatus (offboard and armed) and the odometry; once the flight
// stack disarms after landing, disarm (400, param1 = 0). Any refusal or loss
// ends in kFailed with the reason; a failure while airborne that PX4 does not
// handle itself (odometry lost, a command unanswered) asks PX4 to land
// (VEHICLE_CMD_NAV_LAND 21). Times are the link's clock: simulated in
// lockstep, the wall clock against a real vehicle.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "continuum/config.hpp"
#include "continuum/vehicle/px4_surface.hpp"

namespace continuum::agent {

class Offboard {
 public:
  enum class Phase { kStreaming, kSettingMode, kArming, kFlying, kDisarming, kDone, kFailed };
  enum class Failure {
    kNone,
    kModeRefused,   ///< PX4 refused offboard mode
    kArmingDenied,  ///< PX4 refused to arm
    kAckTimeout,    ///< a command never acknowledged
    kOffboardLost,  ///< PX4 left offboard mode while flying (its own failsafe runs)
    kDisarmed,      ///< PX4 disarmed while flying
    kOdometryLost,  ///< no VehicleOdometry for vehicle.px4.odometry_timeout while flying
  };

  explicit Offboard(const Px4Params& p) : p_(p) {}

  /// A VehicleCommandAck (any command's; those not awaited are ignored).
  void on_ack(const vehicle::px4::Ack& a) { acks_.push_back(a); }
  void on_status(const vehicle::px4::Status& s) { status_ = s; }
  /// A VehicleOdometry received at t_s.
  void on_odometry(double t_s) { last_odometry_s_ = t_s; }

  /// One turn at t_s (before the setpoint of this turn goes out): wants_armed
  /// is the flight stack's setpoint's. Returns the commands to send now.
  std::vector<vehicle::px4::Command> step(double t_s, bool wants_armed);
  /// A turn without odometry (the link's own clock): fails kOdometryLost when
  /// flying and the last odometry is older than the limit.
  std::vector<vehicle::px4::Command> check(double t_s);

  Phase phase() const { return phase_; }
  Failure failure() const { return failure_; }
  bool failed() const { return phase_ == Phase::kFailed; }
  /// Streams OffboardControlMode and setpoints (every phase but kFailed).
  bool streaming() const { return phase_ != Phase::kFailed; }
  /// Once, on failure: what happened, for the agent's stderr.
  std::optional<std::string> take_failure_line();

 private:
  struct Pending {
    vehicle::px4::Command cmd;
    double sent_s = 0.0;
    int attempts = 1;
  };
  std::vector<vehicle::px4::Command> send(const vehicle::px4::Command& c, double t_s);
  /// The awaited command's fate this turn: accepted, refused (with result),
  /// or still open (resent or timed out).
  enum class Outcome { kOpen, kAccepted, kRefused };
  Outcome settle(double t_s, std::vector<vehicle::px4::Command>& out);
  std::vector<vehicle::px4::Command> fail(Failure f, double t_s, std::string why);

  Px4Params p_;
  Phase phase_ = Phase::kStreaming;
  Failure failure_ = Failure::kNone;
  std::optional<double> stream_since_s_;
  std::optional<Pending> pending_;
  std::vector<vehicle::px4::Ack> acks_;
  std::optional<vehicle::px4::Status> status_;
  bool seen_offboard_ = false;  ///< VehicleStatus has shown offboard and armed since arming
  std::optional<double> last_odometry_s_;
  vehicle::px4::Result last_refusal_ = vehicle::px4::Result::kAccepted;
  std::string failure_line_;
  bool failure_said_ = false;
};

const char* to_string(Offboard::Failure f);

}  // namespace continuum::agent
