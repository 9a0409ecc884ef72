#include "continuum/team.hpp"

#include "continuum/formation.hpp"
#include "continuum/trajectory.hpp"

namespace continuum {

std::map<int, Vec3> start_positions(const TeamConfig& cfg) {
  std::map<int, Vec3> out;
  const std::vector<int> leaders = cfg.leader_ids();
  if (cfg.follower_ids().empty()) {
    // Leaders only (e.g. the single-vehicle characterisation): no Formation needed.
    const PlanTrajectory plan(cfg.plan, leaders, cfg.leader_reference());
    const Eigen::MatrixXd p = plan.leader_positions(0.0);
    for (std::size_t i = 0; i < leaders.size(); ++i) {
      const auto r = static_cast<Eigen::Index>(i);
      out[leaders[i]] = Vec3(p(r, 0), p(r, 1), 0.0);
    }
    return out;
  }
  const Formation formation(cfg);
  const PlanTrajectory plan(cfg.plan, formation);
  const Eigen::MatrixXd p = plan.leader_positions(0.0);
  for (std::size_t i = 0; i < formation.leader_ids().size(); ++i) {
    const auto r = static_cast<Eigen::Index>(i);
    out[formation.leader_ids()[i]] = Vec3(p(r, 0), p(r, 1), 0.0);
  }
  for (const auto& [id, r] : formation.global_desired(plan.affine(0.0)))
    if (!formation.is_leader(id)) out[id] = Vec3(r(0), r(1), 0.0);
  return out;
}

double takeoff_climb_s(const TeamConfig& cfg) {
  return Quintic::duration_for_peak_speed(cfg.team.altitude_m, cfg.control.takeoff_speed_m_s);
}

}  // namespace continuum
