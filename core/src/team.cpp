#include "continuum/team.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

#include "continuum/formation.hpp"
#include "continuum/trajectory.hpp"

namespace continuum {

namespace {

// Plan positions (dimension entries) of every agent at plan time 0.
std::map<int, Eigen::VectorXd> plan_start(const TeamConfig& cfg) {
  std::map<int, Eigen::VectorXd> out;
  const std::vector<int> leaders = cfg.leader_ids();
  if (cfg.follower_ids().empty()) {
    // Leaders only (e.g. the single-vehicle characterisation): no Formation needed.
    const PlanTrajectory plan(cfg.plan, leaders, cfg.leader_reference());
    const Eigen::MatrixXd p = plan.leader_positions(0.0);
    for (std::size_t i = 0; i < leaders.size(); ++i)
      out[leaders[i]] = p.row(static_cast<Eigen::Index>(i)).transpose();
    return out;
  }
  const Formation formation(cfg);
  const PlanTrajectory plan(cfg.plan, formation);
  const Eigen::MatrixXd p = plan.leader_positions(0.0);
  for (std::size_t i = 0; i < formation.leader_ids().size(); ++i)
    out[formation.leader_ids()[i]] = p.row(static_cast<Eigen::Index>(i)).transpose();
  for (const auto& [id, r] : formation.global_desired(plan.affine(0.0)))
    if (!formation.is_leader(id)) out[id] = r;
  return out;
}

}  // namespace

std::map<int, Vec3> start_positions(const TeamConfig& cfg) {
  std::map<int, Vec3> out;
  for (const auto& [id, r] : plan_start(cfg)) out[id] = Vec3(r(0), r(1), 0.0);
  return out;
}

std::map<int, double> start_heights(const TeamConfig& cfg) {
  std::map<int, double> out;
  if (cfg.team.dimension != 3) {
    for (const auto& a : cfg.agents) out[a.id] = cfg.team.altitude_m;
    return out;
  }
  for (const auto& [id, r] : plan_start(cfg)) out[id] = r(2);
  return out;
}

double max_start_height_m(const TeamConfig& cfg) {
  double h = 0.0;
  for (const auto& [id, z] : start_heights(cfg)) h = std::max(h, z);
  return h;
}

LowestBall lowest_ball(const TeamConfig& cfg) {
  if (cfg.team.dimension != 3 || cfg.single_vehicle())
    throw std::invalid_argument("lowest_ball: needs a 3-D team with n + 1 leaders");
  const Formation f(cfg);
  const PlanTrajectory plan(cfg.plan, f);
  LowestBall low{std::numeric_limits<double>::infinity(), 0, 0};
  const auto& ends = plan.segment_end_positions();
  for (std::size_t k = 0; k < ends.size(); ++k)
    for (const auto& [id, r] :
         f.global_desired(affine_from_leaders(f.leading_simplex_reference(), ends[k]))) {
      const double h = r(2) - cfg.team.epsilon_m - cfg.team.delta_m;
      if (h < low.height_m) low = {h, id, static_cast<int>(k)};
    }
  return low;
}

GroundGap closest_on_ground(const TeamConfig& cfg) {
  const auto s = start_positions(cfg);
  GroundGap g{std::numeric_limits<double>::infinity(), 0, 0};
  for (auto i = s.begin(); i != s.end(); ++i)
    for (auto j = std::next(i); j != s.end(); ++j) {
      const double d = (i->second - j->second).norm();
      if (d < g.distance_m) g = {d, i->first, j->first};
    }
  return g;
}

double takeoff_climb_s(const TeamConfig& cfg) {
  return Quintic::duration_for_peak_speed(max_start_height_m(cfg), cfg.control.takeoff_speed_m_s);
}

}  // namespace continuum
