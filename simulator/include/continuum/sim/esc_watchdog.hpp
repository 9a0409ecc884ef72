// The ESCs' signal-loss rule of a simulated vehicle (motors interface): an
// ESC drives its motor on the latest command it received, and stops driving
// it (zero throttle: the motor spins down) once no command has come for the
// timeout. A command arriving later drives the motors again.
//
// Why: in real time a late command is replaced by the previous one, and a
// vehicle flown for long on one command diverges (its attitude torques are
// held): an agent killed mid-flight sent its vehicle 3.7 m sideways in the
// 1.5 s before its liveliness was declared lost (docs/reliability.md). A dead
// flight computer's ESCs stop the motors instead, and the vehicle falls where
// it was. In lockstep every vehicle's command is fresh on every tick, so the
// rule never acts there.
#pragma once

#include <optional>

#include "continuum/types.hpp"

namespace continuum::sim {

class EscWatchdog {
 public:
  /// timeout_s (simulated): longest a command drives the motors; > 0.
  /// Throws std::invalid_argument otherwise.
  explicit EscWatchdog(double timeout_s);

  /// A command received at simulated time t_s.
  void receive(const MotorCommand& cmd, double t_s);
  /// What the motors are driven with at t_s: the latest command, or zero
  /// throttle when none has come within the timeout (or none ever).
  MotorCommand output(double t_s) const;
  /// A command was received once and none since for longer than the timeout.
  bool signal_lost(double t_s) const;
  /// Simulated time since the latest command (0 when none ever came).
  double silence_s(double t_s) const;
  double timeout_s() const { return timeout_s_; }

 private:
  double timeout_s_;
  MotorCommand last_{};
  std::optional<double> received_s_;
};

}  // namespace continuum::sim
