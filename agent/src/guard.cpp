#include "continuum/agent/guard.hpp"

#include <cmath>
#include <limits>
#include <stdexcept>

#include "continuum/safety.hpp"

namespace continuum::agent {

Guard::Guard(int id, const TeamConfig& cfg)
    : id_(id),
      leader_(cfg.agent(id).role == Role::kLeader),
      enabled_(cfg.guard.enabled),
      margin_m_(cfg.guard.margin_m),
      epsilon_m_(cfg.team.epsilon_m),
      delta_m_(cfg.team.delta_m),
      formation_(cfg),
      plan_(cfg.plan, formation_) {}

GuardVerdict Guard::check(double tau_s, const Eigen::VectorXd& own,
                          const std::map<int, Eigen::VectorXd>& leaders,
                          const std::map<int, Eigen::VectorXd>& in_neighbours) {
  const int n = formation_.dimension();
  if (own.size() != n) throw std::invalid_argument("guard: own position has the wrong size");
  GuardVerdict v;
  v.containment_margin_m = std::numeric_limits<double>::infinity();
  if (leader_) {
    const Eigen::MatrixXd B =
        bounding_simplex(plan_.leader_positions(tau_s), delta_m_ + epsilon_m_);
    v.containment_margin_m = signed_distance_to_simplex(B, own);
  } else {
    Eigen::MatrixXd P(n + 1, n);
    bool all = true;
    for (int i = 0; i <= n; ++i) {
      const auto it = leaders.find(formation_.leader_ids()[static_cast<std::size_t>(i)]);
      if (it == leaders.end() || it->second.size() != n) {
        all = false;
        break;
      }
      P.row(i) = it->second.transpose();
    }
    if (all) {
      try {
        v.containment_margin_m = signed_distance_to_simplex(P, own) - epsilon_m_;
      } catch (const std::invalid_argument&) {
        // Collapsed leaders have no inside: the worst breach there is.
        v.containment_margin_m = -std::numeric_limits<double>::infinity();
      }
    }
  }
  v.separation_margin_m = std::numeric_limits<double>::infinity();
  for (const auto& [nid, p] : in_neighbours)
    if (nid != id_ && p.size() == n)
      v.separation_margin_m = std::min(v.separation_margin_m, (p - own).norm() - 2.0 * epsilon_m_);
  v.breach = v.containment_margin_m < -margin_m_ || v.separation_margin_m < -margin_m_;
  if (v.breach) ++breaches_;
  if (v.breach && enabled_ && !tripped_) {
    tripped_ = true;
    v.trip = true;
  }
  return v;
}

}  // namespace continuum::agent
