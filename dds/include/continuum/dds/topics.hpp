// Topic names. Per-vehicle topics (not one shared, filtered topic) so that a
// reader gets only what it needs, and so that a DDS Security permissions file
// can say "agent i may publish only continuum/agent/i/*".
#pragma once

#include <string>

namespace continuum::dds::topics {

inline std::string sensors(int id) {
  return "continuum/sim/vehicle/" + std::to_string(id) + "/sensors";
}
inline std::string command(int id) {
  return "continuum/agent/" + std::to_string(id) + "/motor_command";
}
/// The setpoint interface's pair (vehicle.interface = setpoint).
inline std::string odometry(int id) {
  return "continuum/sim/vehicle/" + std::to_string(id) + "/odometry";
}
inline std::string setpoint(int id) {
  return "continuum/agent/" + std::to_string(id) + "/setpoint";
}
inline std::string state(int id) { return "continuum/agent/" + std::to_string(id) + "/state"; }
/// Liveliness tokens (continuum/dds/alive.hpp): one per process.
inline std::string alive(int id) { return "continuum/agent/" + std::to_string(id) + "/alive"; }
inline std::string sim_alive() { return "continuum/sim/alive"; }
inline std::string ground_truth() { return "continuum/sim/ground_truth"; }
inline std::string mission() { return "continuum/mission"; }
/// Injected faults (continuum-launch --fault): the simulator's notices and
/// the launcher's evidence of what it did and saw.
inline std::string fault_notice() { return "continuum/sim/fault_notice"; }
inline std::string launch_evidence() { return "continuum/launch/evidence"; }

}  // namespace continuum::dds::topics
