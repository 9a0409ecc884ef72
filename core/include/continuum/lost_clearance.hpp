// Whether the plan keeps every teammate clear of a lost vehicle (docs/
// theory.md, "Clearance of a lost vehicle"; docs/reliability.md). Every
// input is one every agent has: the config (the leaders' plan, the weights,
// ε, δ, the vehicle interface and its setpoint timeout), the lost agent's id
// and the simulated time of its loss. So every agent and the monitor,
// applying the rule to the same notice, decide alike.
//
// The lost vehicle is taken where the theorem's premise puts it at its loss:
// within δ of its global desired position r_L,HT(t_L), with the plan's
// velocity there. What it does next depends on the interface: with
// `setpoint` its autopilot flies on its last setpoint for
// vehicle.setpoint_timeout, then holds and lands vertically; with `motors`
// its motors stop and it falls, drifting with its velocity (ballistic, no
// drag) until it hits the ground. Its future positions form the obstacle O:
// a polyline, every point of which counts for the whole rest of the flight
// (when the vehicle is where is not certain, so the rule does not rely on
// it). Each teammate stays within δ of its own r_i,HT(t), the lost vehicle
// within δ of O, each is a ball of radius ε; so no two touch (the theorem's
// 2ε separation) if every teammate's remaining desired path keeps
//
//     min_{t ≥ t_L} dist(r_i,HT(t), O) ≥ 2ε + 2δ.
//
// In 2-D the rule works in the formation's plane (a vertical fall or landing
// is a point there); in 3-D with z, the ground at z = 0.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "continuum/config.hpp"

namespace continuum {

struct LostClearance {
  bool clear = true;
  double clearance_m = 0.0;   ///< min over teammates and the rest of the plan of dist(r_i,HT, O)
  double required_m = 0.0;    ///< 2ε + 2δ
  int closest_agent = 0;      ///< the teammate that comes closest (0: none left)
  double closest_at_s = 0.0;  ///< when (simulated)
  /// The hold's clearance: min over teammates of dist(r_i,HT(t_L), O), what
  /// holding the formation where it is leaves (the reaction when not clear).
  double hold_clearance_m = 0.0;
  std::vector<Eigen::VectorXd> obstacle;  ///< O's vertices (team.dimension entries each)
};

/// Simulated-time sampling of the teammates' paths (s): a tenth of a state
/// period at the paper's 60 Hz, far below any motion a plan has.
inline constexpr double kClearanceStep_s = 1.0 / 600.0;
/// Gravity of the ballistic drift (m/s^2), as the simulator's.
inline constexpr double kClearanceGravity_m_s2 = 9.81;

/// The vertices of the lost vehicle's obstacle O, from its desired position
/// p_m and velocity v_m_s at the loss (team.dimension entries), its height
/// above the ground height_m (2-D: team.altitude; 3-D: p's z, ignored then),
/// the interface and the setpoint timeout (s).
std::vector<Eigen::VectorXd> lost_vehicle_path(const Eigen::VectorXd& p_m,
                                               const Eigen::VectorXd& v_m_s, double height_m,
                                               VehicleInterface interface,
                                               double setpoint_timeout_s);

/// Distance (m) from point x to the polyline through `vertices` (one vertex:
/// a point). Throws std::invalid_argument on an empty polyline.
double distance_to_path(const Eigen::VectorXd& x, const std::vector<Eigen::VectorXd>& vertices);

/// The rule for agents `lost` (ids, in the order they were lost; the last is
/// the new one), lost at simulated times `lost_at_s`, with the plan starting
/// at mission_start_s (simulated): every earlier lost vehicle is an obstacle
/// too, the teammates are the agents not lost. Throws std::invalid_argument
/// when the sizes differ, a lost id is not in the team, or the config has no
/// plan the formation can fly (Formation, PlanTrajectory).
LostClearance lost_clearance(const TeamConfig& cfg, const std::vector<int>& lost,
                             const std::vector<double>& lost_at_s, double mission_start_s);

}  // namespace continuum
