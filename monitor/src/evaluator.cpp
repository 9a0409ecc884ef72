#include "continuum/monitor/evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "continuum/local_comm.hpp"
#include "continuum/safety.hpp"

namespace continuum::monitor {

double AgentResult::margin(Constraint c) const {
  switch (c) {
    case Constraint::kContainment:
      return containment_margin_m;
    case Constraint::kCollision:
      return collision_margin_m;
    case Constraint::kLocalDeviation:
      return local_margin_m;
    case Constraint::kGlobalDeviation:
      return global_margin_m;
    case Constraint::kObstacle:
      return obstacle_margin_m;
  }
  return kNan;
}

std::string PlanPhase::name() const {
  if (kind == Kind::kHold) return "hold " + std::to_string(to_waypoint);
  return "segment " + std::to_string(to_waypoint) + " (" + std::to_string(from_waypoint) + "->" +
         std::to_string(to_waypoint) + ")";
}

Evaluator::Evaluator(const TeamConfig& cfg) : cfg_(cfg), dim_(cfg.team.dimension) {
  if (dim_ != 2 && dim_ != 3)
    throw std::invalid_argument("monitor: team.dimension must be 2 or 3, found " +
                                std::to_string(dim_));
  for (const auto& a : cfg_.agents) {
    ids_.push_back(a.id);
    if (a.role == Role::kLeader) leaders_.push_back(a.id);
  }
  if (ids_.empty()) throw std::invalid_argument("monitor: the team has no agent");
  if (cfg_.single_vehicle()) {
    Eigen::MatrixXd P0(1, dim_);
    P0.row(0) = cfg_.agents.front().position_m.transpose();
    plan_ = std::make_unique<PlanTrajectory>(cfg_.plan, leaders_, P0);
  } else {
    formation_ = std::make_unique<Formation>(cfg_);
    leaders_ = formation_->leader_ids();
    plan_ = std::make_unique<PlanTrajectory>(cfg_.plan, *formation_);
    planned_sigma_ = plan_->min_singular_value().value;
    bool feasible = false;
    local_bound_ = cfg_.team.follower_mode == FollowerMode::kLocal;
    if (local_bound_) {
      // A local follower is as far from r_HT as its in-neighbours' errors
      // propagate, so delta does not bound it; the vehicles' own delta_l does.
      const LocalTheorem1 lt = local_theorem1(*formation_, cfg_.team.epsilon_m, delta_local_m());
      lambda_min_ = lt.lambda_min;
      feasible = lt.feasible;
    } else {
      const Theorem1 t = theorem1(*formation_, cfg_.team.epsilon_m, cfg_.team.delta_m);
      lambda_min_ = t.lambda_min;
      feasible = t.feasible;
    }
    plan_satisfies_ = feasible && planned_sigma_ >= lambda_min_;
  }

  const auto& arrive = plan_->waypoint_times();
  for (std::size_t k = 0; k < arrive.size() && k < cfg_.plan.waypoints.size(); ++k) {
    const auto& wp = cfg_.plan.waypoints[k];
    const int w = static_cast<int>(k);
    if (k > 0) {
      const double T = cfg_.plan.segment_time_s(k);
      phases_.push_back({PlanPhase::Kind::kMotion, w - 1, w, arrive[k] - T, arrive[k]});
    }
    if (wp.hold_s > 0.0)
      phases_.push_back({PlanPhase::Kind::kHold, w, w, arrive[k], arrive[k] + wp.hold_s});
  }
}

bool Evaluator::is_leader(int id) const {
  return std::find(leaders_.begin(), leaders_.end(), id) != leaders_.end();
}

bool Evaluator::applicable(Constraint c) const {
  switch (c) {
    case Constraint::kContainment:
      return has_formation();
    case Constraint::kCollision:
      return ids_.size() >= 2;
    case Constraint::kLocalDeviation:
    case Constraint::kGlobalDeviation:
      return true;
    case Constraint::kObstacle:
      return !cfg_.obstacles.empty();
  }
  return false;
}

int Evaluator::phase_index(double tau) const {
  if (!(tau >= 0.0) || tau > plan_duration_s() || phases_.empty()) return -1;
  for (std::size_t i = 0; i < phases_.size(); ++i)
    if (tau >= phases_[i].start_s && tau < phases_[i].end_s) return static_cast<int>(i);
  return static_cast<int>(phases_.size()) - 1;  // tau == duration: the last phase's end
}

Eigen::MatrixXd Evaluator::desired_leading_simplex(double tau) const {
  return plan_->leader_positions(tau);
}

Eigen::MatrixXd Evaluator::bounding_simplex_at(double tau) const {
  if (!has_formation()) throw std::logic_error("bounding_simplex_at: a single vehicle has none");
  return bounding_simplex(desired_leading_simplex(tau), D_l_m());
}

Vec3 Evaluator::lift(const Eigen::VectorXd& r) const {
  Vec3 v(r(0), r(1), cfg_.team.altitude_m);
  if (dim_ == 3) v.z() = r(2);
  return v;
}

Vec3 Evaluator::global_desired(int id, double tau) const {
  if (!has_formation()) return lift(plan_->leader_positions(tau).row(0).transpose());
  const auto gd = formation_->global_desired(plan_->affine(tau));
  const auto it = gd.find(id);
  if (it == gd.end()) throw std::out_of_range("global_desired: no agent " + std::to_string(id));
  return lift(it->second);
}

Evaluation Evaluator::evaluate(const Sample& s, std::optional<double> plan_time_s) const {
  Evaluation e;
  e.tick = s.tick;
  e.time_s = s.time_s;
  std::map<int, Vec3> r;
  for (int id : ids_) {
    const auto it = s.agents.find(id);
    if (it == s.agents.end())
      throw std::invalid_argument("evaluate: sample of tick " + std::to_string(s.tick) +
                                  " lacks agent " + std::to_string(id));
    r[id] = it->second.position_m;
  }
  std::map<int, Vec3> desired;
  Eigen::MatrixXd bounding;
  if (plan_time_s) {
    const double tau = *plan_time_s;
    e.plan_time_s = tau;
    e.phase = phase_index(tau);
    for (int id : ids_) desired[id] = Vec3::Constant(kNan);
    if (has_formation()) {
      for (const auto& [id, v] : formation_->global_desired(plan_->affine(tau)))
        desired[id] = lift(v);
      bounding = bounding_simplex(desired_leading_simplex(tau), D_l_m());
    } else {
      desired[ids_.front()] = global_desired(ids_.front(), tau);
    }
  }
  Eigen::MatrixXd P;
  if (has_formation()) {
    P.resize(static_cast<Eigen::Index>(leaders_.size()), dim_);
    for (std::size_t k = 0; k < leaders_.size(); ++k)
      P.row(static_cast<Eigen::Index>(k)) = planar(r[leaders_[k]]).transpose();
    e.min_singular_value = actual_min_singular_value(formation_->leading_simplex_reference(), P);
  }
  const auto nearest = nearest_neighbors(r);

  for (int id : ids_) {
    const AgentInput& in = s.agents.at(id);
    AgentResult a;
    a.id = id;
    a.leader = is_leader(id);
    if (has_formation()) {
      if (!a.leader) {
        const Containment c = follower_containment(P, planar(in.position_m), epsilon_m());
        a.containment_distance_m = c.distance_m;
        a.containment_margin_m = c.margin_m;
      } else if (plan_time_s) {
        const double d = signed_distance_to_simplex(bounding, planar(in.position_m));
        a.containment_distance_m = d;
        a.containment_margin_m = d;
      }
    }
    if (applicable(Constraint::kCollision)) {
      const Neighbor& nb = nearest.at(id);
      a.nearest_id = nb.id;
      a.nearest_m = nb.distance_m;
      a.collision_margin_m = collision_margin(nb.distance_m, epsilon_m());
    }
    if (applicable(Constraint::kObstacle)) {
      a.obstacle_margin_m =
          obstacle_clearance(cfg_.obstacles, planar(in.position_m), epsilon_m()).margin_m;
    }
    a.local_deviation_m = deviation(in.position_m, in.local_desired_m);
    a.local_margin_m = deviation_margin(a.local_deviation_m, delta_m());
    if (plan_time_s) {
      a.global_desired_m = desired.at(id);
      a.global_deviation_m = deviation(in.position_m, a.global_desired_m);
      a.global_margin_m = deviation_margin(a.global_deviation_m, delta_m());
      a.reported_global_error_m =
          (planar(in.reported_global_m) - planar(a.global_desired_m)).norm();
    }
    e.agents.push_back(a);
  }
  return e;
}

void MissionPhase::command(double mission_start_time_s, bool land_now) {
  start_ = mission_start_time_s;
  land_now_ = land_now_ || land_now;
}

std::optional<double> MissionPhase::plan_time(double time_s) const {
  if (!start_) return std::nullopt;
  return time_s - *start_;
}

bool MissionPhase::judge(const Sample& s) {
  const auto tau = plan_time(s.time_s);
  if (!tau || cut_) return false;
  if (land_now_) {
    for (const auto& [id, a] : s.agents)
      if (a.mode == FlightMode::kLand || a.mode == FlightMode::kLanded ||
          a.mode == FlightMode::kIdle) {
        cut_ = *tau;
        return false;
      }
  }
  return *tau >= 0.0 && *tau <= duration_;
}

}  // namespace continuum::monitor
