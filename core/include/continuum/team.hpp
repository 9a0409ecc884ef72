// Facts about a configured team that several processes must agree on.
#pragma once

#include <map>

#include "continuum/config.hpp"
#include "continuum/types.hpp"

namespace continuum {

/// Where each agent starts, on the ground under its plan position at plan
/// time 0 (leaders at the first waypoint, followers at r_HT(0)), z = 0.
std::map<int, Vec3> start_positions(const TeamConfig& cfg);

/// Height (m) each agent climbs to before the plan starts: team.altitude in
/// 2-D; in 3-D the z of its plan position at plan time 0.
std::map<int, double> start_heights(const TeamConfig& cfg);
/// The highest of start_heights (the team's climb).
double max_start_height_m(const TeamConfig& cfg);

/// 3-D: the lowest point over the plan of any vehicle's ball grown by delta,
/// z_HT,i - epsilon - delta. Every r_HT moves on a straight line between its
/// waypoint positions (the leaders' segments are straight and r_HT is affine
/// in them), so the minimum is at a waypoint.
struct LowestBall {
  double height_m = 0.0;
  int agent = 0;
  int waypoint = 0;  ///< index into plan.waypoints
};
/// Throws std::invalid_argument for a team that is not 3-D or a single vehicle.
LowestBall lowest_ball(const TeamConfig& cfg);

/// 3-D: the two agents that stand closest on the ground below their start
/// positions (they take off vertically there), and that distance (m).
struct GroundGap {
  double distance_m = 0.0;
  int a = 0, b = 0;
};
GroundGap closest_on_ground(const TeamConfig& cfg);

/// Seconds the take-off climb lasts: every flight stack climbs to its start
/// height (team.altitude in 2-D, the highest start_heights in 3-D) with a
/// rest-to-rest quintic whose peak rate is control.takeoff_speed.
double takeoff_climb_s(const TeamConfig& cfg);

}  // namespace continuum
