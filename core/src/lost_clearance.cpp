#include "continuum/lost_clearance.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "continuum/formation.hpp"
#include "continuum/trajectory.hpp"

namespace continuum {

namespace {

// A fall's parabola in 3-D, as this many straight pieces: the chord's
// distance from the arc is under a millimetre for any fall of a few metres.
constexpr int kFallPieces = 32;

}  // namespace

std::vector<Eigen::VectorXd> lost_vehicle_path(const Eigen::VectorXd& p_m,
                                               const Eigen::VectorXd& v_m_s, double height_m,
                                               VehicleInterface interface,
                                               double setpoint_timeout_s) {
  const Eigen::Index n = p_m.size();
  std::vector<Eigen::VectorXd> out{p_m};
  if (interface == VehicleInterface::kSetpoint) {
    // Its last setpoint's velocity for the timeout, then a hold and a
    // vertical landing (a point in the plane of a 2-D team).
    const Eigen::VectorXd hold = p_m + v_m_s * setpoint_timeout_s;
    out.push_back(hold);
    if (n == 3) {
      Eigen::VectorXd ground = hold;
      ground(2) = 0.0;
      out.push_back(ground);
    }
    return out;
  }
  const double g = kClearanceGravity_m_s2;
  if (n == 3) {
    const double z = std::max(p_m(2), 0.0), vz = v_m_s(2);
    const double t_fall = (vz + std::sqrt(vz * vz + 2.0 * g * z)) / g;
    for (int k = 1; k <= kFallPieces; ++k) {
      const double t = t_fall * k / kFallPieces;
      Eigen::VectorXd x = p_m + v_m_s * t;
      x(2) = std::max(p_m(2) + vz * t - 0.5 * g * t * t, 0.0);
      out.push_back(x);
    }
    return out;
  }
  // The plane's motion is uniform while it falls height_m from rest vertically.
  out.push_back(p_m + v_m_s * std::sqrt(2.0 * std::max(height_m, 0.0) / g));
  return out;
}

double distance_to_path(const Eigen::VectorXd& x, const std::vector<Eigen::VectorXd>& vertices) {
  if (vertices.empty()) throw std::invalid_argument("distance_to_path: an empty path");
  double best = (x - vertices.front()).norm();
  for (std::size_t k = 1; k < vertices.size(); ++k) {
    const Eigen::VectorXd& a = vertices[k - 1];
    const Eigen::VectorXd ab = vertices[k] - a;
    const double len2 = ab.squaredNorm();
    const double u = len2 > 0.0 ? std::clamp((x - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (x - (a + u * ab)).norm());
  }
  return best;
}

LostClearance lost_clearance(const TeamConfig& cfg, const std::vector<int>& lost,
                             const std::vector<double>& lost_at_s, double mission_start_s) {
  if (lost.empty() || lost.size() != lost_at_s.size())
    throw std::invalid_argument("lost_clearance: one loss time per lost agent");
  const Formation formation(cfg);
  const PlanTrajectory plan(cfg.plan, formation);
  for (int id : lost)
    if (!formation.has(id))
      throw std::invalid_argument("lost_clearance: the team has no agent " + std::to_string(id));
  const auto plan_time = [&](double t_s) {
    return std::clamp(t_s - mission_start_s, 0.0, plan.duration_s());
  };

  LostClearance out;
  out.required_m = 2.0 * cfg.team.epsilon_m + 2.0 * cfg.team.delta_m;
  std::vector<std::vector<Eigen::VectorXd>> obstacles;
  for (std::size_t k = 0; k < lost.size(); ++k) {
    const double tau = plan_time(lost_at_s[k]);
    const Eigen::VectorXd p = formation.global_desired(plan.affine(tau)).at(lost[k]);
    // Before the plan moves and after it ends the formation is at rest.
    const bool moving = lost_at_s[k] - mission_start_s >= 0.0 && tau < plan.duration_s();
    const Eigen::VectorXd v = moving ? formation.global_desired(plan.affine_rate(tau)).at(lost[k])
                                     : Eigen::VectorXd::Zero(p.size());
    obstacles.push_back(lost_vehicle_path(p, v, cfg.team.altitude_m, cfg.vehicle.interface,
                                          cfg.vehicle.setpoint_timeout_s));
  }
  out.obstacle = obstacles.back();

  std::vector<int> teammates;
  for (int id : formation.ids())
    if (std::find(lost.begin(), lost.end(), id) == lost.end()) teammates.push_back(id);
  out.clearance_m = out.hold_clearance_m = std::numeric_limits<double>::infinity();
  if (teammates.empty()) return out;

  // From the newest loss on: what came before it was judged at its own loss.
  const double t0 = plan_time(lost_at_s.back());
  const double t_end = plan.duration_s();
  const auto steps = static_cast<long>(std::ceil((t_end - t0) / kClearanceStep_s));
  for (long s = 0; s <= steps; ++s) {
    const double tau = std::min(t0 + static_cast<double>(s) * kClearanceStep_s, t_end);
    const auto desired = formation.global_desired(plan.affine(tau));
    for (int id : teammates) {
      for (const auto& o : obstacles) {
        const double d = distance_to_path(desired.at(id), o);
        if (s == 0) out.hold_clearance_m = std::min(out.hold_clearance_m, d);
        if (d < out.clearance_m) {
          out.clearance_m = d;
          out.closest_agent = id;
          out.closest_at_s = mission_start_s + tau;
        }
      }
    }
  }
  out.clear = out.clearance_m >= out.required_m;
  return out;
}

}  // namespace continuum
