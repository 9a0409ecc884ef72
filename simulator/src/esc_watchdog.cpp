#include "continuum/sim/esc_watchdog.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace continuum::sim {

EscWatchdog::EscWatchdog(double timeout_s) : timeout_s_(timeout_s) {
  if (!std::isfinite(timeout_s) || timeout_s <= 0.0)
    throw std::invalid_argument("EscWatchdog: the timeout must be a positive time, found " +
                                std::to_string(timeout_s) + " s");
}

void EscWatchdog::receive(const MotorCommand& cmd, double t_s) {
  last_ = cmd;
  received_s_ = t_s;
}

MotorCommand EscWatchdog::output(double t_s) const {
  if (!received_s_ || signal_lost(t_s)) return MotorCommand{};
  return last_;
}

bool EscWatchdog::signal_lost(double t_s) const {
  return received_s_ && t_s - *received_s_ > timeout_s_;
}

double EscWatchdog::silence_s(double t_s) const { return received_s_ ? t_s - *received_s_ : 0.0; }

}  // namespace continuum::sim
