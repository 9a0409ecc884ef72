// The onboard guard: the monitor's containment and separation rules, acted on
// by the vehicle itself (docs/reliability.md, "Onboard guard"). DDS-free: the
// node hands it the vehicle's own position, the leaders' and in-neighbours'
// positions from the states it receives, and the plan time.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>

#include "continuum/config.hpp"
#include "continuum/formation.hpp"
#include "continuum/trajectory.hpp"

namespace continuum::agent {

struct GuardVerdict {
  double containment_margin_m = 0.0;  ///< >= 0 inside (see Guard::check)
  double separation_margin_m = 0.0;   ///< nearest heard in-neighbour minus 2 epsilon
  bool breach = false;                ///< either margin below -guard.margin
  bool trip = false;                  ///< the first breach: take the failsafe now
};

class Guard {
 public:
  /// Throws std::invalid_argument for an id not in the team or a team
  /// without a formation (the single vehicle has nothing to guard).
  Guard(int id, const TeamConfig& cfg);

  bool enabled() const { return enabled_; }

  /// One check at plan time tau_s. own: the vehicle's planar position
  /// (team.dimension entries). leaders: the leaders' positions it has heard,
  /// by id; in_neighbours: likewise for its in-neighbours.
  /// A leader's containment is its signed distance to the bounding simplex
  /// (the plan's desired leading simplex, facets out by delta + epsilon); a
  /// follower's is its signed distance to the leaders' actual simplex minus
  /// epsilon (every leader must have been heard; otherwise it is not judged
  /// and counts as +infinity). Separation: to the in-neighbours heard.
  GuardVerdict check(double tau_s, const Eigen::VectorXd& own,
                     const std::map<int, Eigen::VectorXd>& leaders,
                     const std::map<int, Eigen::VectorXd>& in_neighbours);

  std::uint32_t breaches() const { return breaches_; }  ///< checks that found a breach
  bool tripped() const { return tripped_; }

 private:
  int id_;
  bool leader_;
  bool enabled_;
  double margin_m_, epsilon_m_, delta_m_;
  Formation formation_;
  PlanTrajectory plan_;
  std::uint32_t breaches_ = 0;
  bool tripped_ = false;
};

}  // namespace continuum::agent
