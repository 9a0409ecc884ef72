// One sample of a flight (every agent at one tick) evaluated against the four
// constraints and the config's obstacles, with the team's formation and plan.
// DDS-free.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "continuum/config.hpp"
#include "continuum/formation.hpp"
#include "continuum/monitor/constraints.hpp"
#include "continuum/trajectory.hpp"
#include "continuum/types.hpp"

namespace continuum::monitor {

/// What the monitor knows of one agent at one tick.
struct AgentInput {
  FlightMode mode = FlightMode::kIdle;
  Vec3 position_m = Vec3::Zero();         ///< r_i used for the constraints (truth, or the estimate)
  std::optional<Vec3> truth_m;            ///< simulator's true position, when there is one
  std::optional<Quat> attitude;           ///< simulator's true attitude (body to world), when known
  Vec3 estimate_m = Vec3::Zero();         ///< the agent's own estimate
  Vec3 local_desired_m = Vec3::Zero();    ///< r_i,d as the agent published it
  Vec3 reported_global_m = Vec3::Zero();  ///< r_i,HT as the agent published it
  bool mission_complete = false;
};

/// Every agent of the team at one tick.
struct Sample {
  std::uint64_t tick = 0;
  double time_s = 0.0;  ///< simulated time
  std::map<int, AgentInput> agents;
};

/// Not available (before the mission start is known) or not applicable.
inline constexpr double kNan = std::numeric_limits<double>::quiet_NaN();

struct AgentResult {
  int id = 0;
  bool leader = false;
  Vec3 global_desired_m = Vec3::Constant(kNan);  ///< r_i,HT from the plan
  /// Follower: signed distance to the actual leading simplex. Leader: to the
  /// bounding simplex of the desired leading simplex (m).
  double containment_distance_m = kNan;
  double containment_margin_m = kNan;
  int nearest_id = -1;
  double nearest_m = kNan;
  double collision_margin_m = kNan;
  double local_deviation_m = kNan;
  double local_margin_m = kNan;
  double global_deviation_m = kNan;
  double global_margin_m = kNan;
  /// The vehicle's ball's clearance from the nearest obstacle (obstacle_clearance).
  double obstacle_margin_m = kNan;
  /// |reported r_i,HT - plan's r_i,HT|: nonzero means agent and monitor
  /// disagree about plan time (m).
  double reported_global_error_m = kNan;

  double margin(Constraint c) const;
};

struct Evaluation {
  std::uint64_t tick = 0;
  double time_s = 0.0;
  double plan_time_s = kNan;         ///< tau = t - mission_start_time_s, NaN before it is known
  int phase = -1;                    ///< index into Evaluator::phases(), -1 outside [0, duration]
  bool judged = false;               ///< in the mission phase (set by MissionPhase)
  double min_singular_value = kNan;  ///< of the actual Q (NaN without a formation)
  std::vector<AgentResult> agents;   ///< in Evaluator::ids() order
};

/// A stretch of the plan: the rest at a waypoint, or the motion into one.
struct PlanPhase {
  enum class Kind { kHold, kMotion };
  Kind kind = Kind::kHold;
  int from_waypoint = 0;  ///< hold: the waypoint; motion: where it starts
  int to_waypoint = 0;    ///< hold: the waypoint; motion: where it ends
  double start_s = 0.0;   ///< plan time
  double end_s = 0.0;
  std::string name() const;  ///< "hold 0", "segment 1 (0->1)"
};

/// The team and its plan, ready to evaluate samples.
class Evaluator {
 public:
  /// Throws std::invalid_argument if the team cannot be evaluated.
  explicit Evaluator(const TeamConfig& cfg);

  const TeamConfig& config() const { return cfg_; }
  const std::vector<int>& ids() const { return ids_; }  ///< config order
  bool is_leader(int id) const;
  bool has_formation() const { return formation_ != nullptr; }
  const Formation* formation() const { return formation_.get(); }
  const PlanTrajectory& plan() const { return *plan_; }
  /// Containment and collision need a team; a single vehicle has only
  /// deviations; the obstacle constraint needs obstacles in the config.
  bool applicable(Constraint c) const;
  /// Listed in the text summary and the live view: all but an obstacle
  /// constraint without obstacles, so the paper's teams read as its four.
  bool listed(Constraint c) const { return c != Constraint::kObstacle || applicable(c); }

  double epsilon_m() const { return cfg_.team.epsilon_m; }
  double delta_m() const { return cfg_.team.delta_m; }
  double D_l_m() const { return cfg_.team.delta_m + cfg_.team.epsilon_m; }
  /// Theorem 1's lambda_min (NaN for a single vehicle). A local-mode team is
  /// judged as continuum-plan check judges it: with every agent's propagated
  /// bound A_i delta_l (local_theorem1), not with delta.
  double lambda_min() const { return lambda_min_; }
  /// lambda_min comes from the propagated local bound (follower_mode local).
  bool local_bound() const { return local_bound_; }
  /// delta_l of the local bound (team.delta_local, else team.delta; m).
  double delta_local_m() const { return cfg_.team.local_delta_m(); }
  /// Before the flight: the deviation bounds fit the reference (Theorem 1's
  /// feasibility) and the plan's min sigma_min(Q) is at least lambda_min.
  /// Always false for a single vehicle.
  bool plan_satisfies_theorem1() const { return plan_satisfies_; }
  /// min over the plan of sigma_min(Q(t)) (NaN for a single vehicle).
  double planned_min_singular_value() const { return planned_sigma_; }

  double plan_duration_s() const { return plan_->duration_s(); }
  const std::vector<PlanPhase>& phases() const { return phases_; }
  /// The phase containing plan time tau, -1 outside [0, duration]. A motion's
  /// end instant belongs to it when no hold follows.
  int phase_index(double tau) const;

  /// r_i,HT at plan time tau: (x, y) from Q r_i,0 + d and z the altitude for a
  /// planar team; all three coordinates from the plan for dimension 3.
  Vec3 global_desired(int id, double tau) const;
  /// Desired leading simplex at tau: leaders' plan positions, rows in leader order.
  Eigen::MatrixXd desired_leading_simplex(double tau) const;
  Eigen::MatrixXd bounding_simplex_at(double tau) const;

  /// Every margin of the sample. plan_time_s empty: before the mission start
  /// is known, so global deviation and leader containment are NaN.
  /// Throws std::invalid_argument if the sample lacks an agent of the team.
  Evaluation evaluate(const Sample& s, std::optional<double> plan_time_s) const;

 private:
  Eigen::VectorXd planar(const Vec3& r) const { return r.head(dim_); }
  // A plan position (dimension entries) in 3-D: a planar team flies at the altitude.
  Vec3 lift(const Eigen::VectorXd& r) const;

  TeamConfig cfg_;
  int dim_ = 2;
  std::vector<int> ids_;
  std::vector<int> leaders_;
  std::unique_ptr<Formation> formation_;
  std::unique_ptr<PlanTrajectory> plan_;
  std::vector<PlanPhase> phases_;
  double lambda_min_ = kNan;
  double planned_sigma_ = kNan;
  bool local_bound_ = false;
  bool plan_satisfies_ = false;
};

/// Which samples are judged: the mission phase. A sample is judged when the
/// mission start is known and its plan time tau lies in [0, plan duration],
/// until an operator's land_now has been received and some agent reports
/// Land, Landed or Idle: from that sample on, nothing more is judged (the
/// flight was cut short on purpose). An agent that lands or fails without an
/// order stays judged, so its departure shows as violations.
class MissionPhase {
 public:
  explicit MissionPhase(double plan_duration_s) : duration_(plan_duration_s) {}

  /// The latest MissionCommand.
  void command(double mission_start_time_s, bool land_now);
  std::optional<double> mission_start_time_s() const { return start_; }
  std::optional<double> plan_time(double time_s) const;
  /// Call once per sample, in time order.
  bool judge(const Sample& s);
  /// Plan time of the first sample cut off by an ordered landing.
  std::optional<double> cut_at_plan_time_s() const { return cut_; }

 private:
  double duration_;
  std::optional<double> start_;
  bool land_now_ = false;
  std::optional<double> cut_;
};

}  // namespace continuum::monitor
