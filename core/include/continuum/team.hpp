// Facts about a configured team that several processes must agree on.
#pragma once

#include <map>

#include "continuum/config.hpp"
#include "continuum/types.hpp"

namespace continuum {

/// Where each agent starts, on the ground under its plan position at plan
/// time 0 (leaders at the first waypoint, followers at r_HT(0)), z = 0.
std::map<int, Vec3> start_positions(const TeamConfig& cfg);

/// Seconds the take-off climb lasts: every flight stack climbs team.altitude
/// with a rest-to-rest quintic whose peak rate is control.takeoff_speed.
double takeoff_climb_s(const TeamConfig& cfg);

}  // namespace continuum
