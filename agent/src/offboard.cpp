#include "continuum/agent/offboard.hpp"

#include <cstdio>

namespace continuum::agent {

namespace px4 = vehicle::px4;

namespace {

std::string fmt(const char* format, double a, double b = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, format, a, b);
  return buf;
}

const char* command_name(std::uint32_t c) {
  switch (c) {
    case px4::kCmdDoSetMode:
      return "VEHICLE_CMD_DO_SET_MODE (offboard)";
    case px4::kCmdArmDisarm:
      return "VEHICLE_CMD_COMPONENT_ARM_DISARM";
    case px4::kCmdNavLand:
      return "VEHICLE_CMD_NAV_LAND";
  }
  return "a vehicle command";
}

}  // namespace

const char* to_string(Offboard::Failure f) {
  switch (f) {
    case Offboard::Failure::kNone:
      return "none";
    case Offboard::Failure::kModeRefused:
      return "offboard mode refused";
    case Offboard::Failure::kArmingDenied:
      return "arming denied";
    case Offboard::Failure::kAckTimeout:
      return "command not acknowledged";
    case Offboard::Failure::kOffboardLost:
      return "offboard lost";
    case Offboard::Failure::kDisarmed:
      return "disarmed in flight";
    case Offboard::Failure::kOdometryLost:
      return "odometry lost";
  }
  return "unknown";
}

std::vector<px4::Command> Offboard::send(const px4::Command& c, double t_s) {
  pending_ = Pending{c, t_s, 1};
  acks_.clear();
  return {c};
}

Offboard::Outcome Offboard::settle(double t_s, std::vector<px4::Command>& out) {
  for (const px4::Ack& a : acks_) {
    if (a.command != pending_->cmd.command) continue;
    if (a.result == px4::Result::kAccepted) {
      pending_.reset();
      acks_.clear();
      return Outcome::kAccepted;
    }
    // PX4 answers IN_PROGRESS and TEMPORARILY_REJECTED for what may still
    // succeed: the command is sent again on the ack timeout.
    if (a.result != px4::Result::kInProgress && a.result != px4::Result::kTemporarilyRejected) {
      last_refusal_ = a.result;
      acks_.clear();
      return Outcome::kRefused;
    }
  }
  acks_.clear();
  if (t_s - pending_->sent_s >= p_.ack_timeout_s) {
    if (pending_->attempts >= p_.command_attempts) {
      out = fail(Failure::kAckTimeout, t_s,
                 std::string(command_name(pending_->cmd.command)) +
                     fmt(" unacknowledged after %.0f attempt(s), %.3f s apart", p_.command_attempts,
                         p_.ack_timeout_s));
      return Outcome::kOpen;
    }
    ++pending_->attempts;
    pending_->sent_s = t_s;
    out.push_back(pending_->cmd);
  }
  return Outcome::kOpen;
}

std::vector<px4::Command> Offboard::fail(Failure f, double t_s, std::string why) {
  const bool airborne = phase_ == Phase::kFlying || phase_ == Phase::kDisarming;
  phase_ = Phase::kFailed;
  failure_ = f;
  pending_.reset();
  failure_line_ = std::string("PX4 ") + to_string(f) + fmt(" at t = %.3f s: ", t_s) + why;
  // PX4 runs its own failsafe when it leaves offboard or disarms; otherwise
  // the vehicle is told to land where it is.
  if (airborne && f != Failure::kOffboardLost && f != Failure::kDisarmed) {
    failure_line_ += "; asked PX4 to land (VEHICLE_CMD_NAV_LAND)";
    return {px4::Command{px4::kCmdNavLand, 0.0f, 0.0f}};
  }
  return {};
}

std::optional<std::string> Offboard::take_failure_line() {
  if (!failed() || failure_said_) return std::nullopt;
  failure_said_ = true;
  return failure_line_;
}

std::vector<px4::Command> Offboard::check(double t_s) {
  if (phase_ != Phase::kFlying || !last_odometry_s_) return {};
  if (t_s - *last_odometry_s_ < p_.odometry_timeout_s) return {};
  return fail(Failure::kOdometryLost, t_s,
              fmt("no VehicleOdometry for %.3f s (vehicle.px4.odometry_timeout %.3f s)",
                  t_s - *last_odometry_s_, p_.odometry_timeout_s));
}

std::vector<px4::Command> Offboard::step(double t_s, bool wants_armed) {
  std::vector<px4::Command> out;
  if (phase_ == Phase::kFailed || phase_ == Phase::kDone) return out;
  if (!stream_since_s_) stream_since_s_ = t_s;
  if (auto c = check(t_s); failed()) return c;
  switch (phase_) {
    case Phase::kStreaming:
      // PX4 takes offboard mode only once the proof-of-life stream has flowed.
      if (wants_armed && t_s - *stream_since_s_ >= p_.stream_before_offboard_s)
        out = send({px4::kCmdDoSetMode, px4::kModeCustom, px4::kMainModeOffboard}, t_s);
      if (!out.empty()) phase_ = Phase::kSettingMode;
      break;
    case Phase::kSettingMode:
      switch (settle(t_s, out)) {
        case Outcome::kAccepted:
          out = send({px4::kCmdArmDisarm, 1.0f, 0.0f}, t_s);
          phase_ = Phase::kArming;
          break;
        case Outcome::kRefused:
          return fail(Failure::kModeRefused, t_s,
                      std::string("VEHICLE_CMD_DO_SET_MODE answered ") + to_string(last_refusal_));
        case Outcome::kOpen:
          break;
      }
      break;
    case Phase::kArming:
      switch (settle(t_s, out)) {
        case Outcome::kAccepted:
          phase_ = Phase::kFlying;
          seen_offboard_ = false;
          break;
        case Outcome::kRefused:
          return fail(
              Failure::kArmingDenied, t_s,
              std::string("VEHICLE_CMD_COMPONENT_ARM_DISARM answered ") + to_string(last_refusal_));
        case Outcome::kOpen:
          break;
      }
      break;
    case Phase::kFlying:
      if (status_) {
        const bool offboard = status_->nav_state == px4::kNavStateOffboard;
        // The status may trail the acks: judge it once it has shown the flight.
        if (offboard && status_->armed) seen_offboard_ = true;
        if (seen_offboard_ && !status_->armed)
          return fail(Failure::kDisarmed, t_s, "VehicleStatus says disarmed");
        if (seen_offboard_ && !offboard)
          return fail(Failure::kOffboardLost, t_s,
                      fmt("VehicleStatus nav_state %.0f, not offboard (14); PX4's failsafe flies "
                          "the vehicle",
                          status_->nav_state));
      }
      if (!wants_armed) {
        out = send({px4::kCmdArmDisarm, 0.0f, 0.0f}, t_s);
        phase_ = Phase::kDisarming;
      }
      break;
    case Phase::kDisarming:
      if (settle(t_s, out) == Outcome::kAccepted) phase_ = Phase::kDone;
      // A refused disarm leaves PX4's auto-disarm after landing to do it.
      else if (!failed() && last_refusal_ != px4::Result::kAccepted)
        phase_ = Phase::kDone;
      break;
    case Phase::kDone:
    case Phase::kFailed:
      break;
  }
  return out;
}

}  // namespace continuum::agent
