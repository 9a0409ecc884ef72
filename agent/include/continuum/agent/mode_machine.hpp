// The flight-mode state machine: idle -> takeoff -> hold -> mission -> land ->
// landed, with failsafe reachable from every airborne mode. It decides
// transitions only; the flight stack supplies the progress flags.
#pragma once

#include <cstdint>

#include "continuum/types.hpp"

namespace continuum::agent {

enum class Command : std::uint8_t { kTakeoff, kStartMission, kLand, kFailsafe };

const char* to_string(Command c);

/// Progress of the flight, evaluated by the flight stack every tick.
struct ModeInputs {
  bool takeoff_complete = false;  ///< climb profile done and within hold tolerance
  bool mission_done = false;      ///< plan flown and land_delay elapsed (auto_land on)
  bool touchdown = false;         ///< land detector: on the ground
};

class ModeMachine {
 public:
  FlightMode mode() const { return mode_; }
  double mode_since_s() const { return since_s_; }
  /// start_mission came before the take-off completed: the take-off goes on
  /// to the mission.
  bool mission_pending() const { return mission_pending_; }

  /// Applies a command at time t_s; returns false (and changes nothing) if the
  /// command is not valid in the current mode:
  ///   takeoff:       idle, landed -> takeoff
  ///   start_mission: hold -> mission; idle, landed, takeoff: pending, so the
  ///                  take-off that follows goes on to mission instead of hold
  ///   land:          takeoff, hold, mission -> land
  ///   failsafe:      takeoff, hold, mission, land -> failsafe
  bool command(Command c, double t_s);

  /// Automatic transitions; returns the mode after them.
  ///   takeoff --complete--> hold (or mission if one is pending)
  ///   mission --done--> land;  land, failsafe --touchdown--> landed
  FlightMode step(double t_s, const ModeInputs& in);

  /// Whether the mode is one where the motors run.
  static bool airborne(FlightMode m);

 private:
  void enter(FlightMode m, double t_s);

  FlightMode mode_ = FlightMode::kIdle;
  double since_s_ = 0.0;
  bool mission_pending_ = false;
};

}  // namespace continuum::agent
