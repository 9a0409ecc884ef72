// Safe plans by construction (docs/theory.md section 9): from what the team
// must do (goal poses), the environment (obstacles) and the single-vehicle
// characterisation delta(v_max), design the leaders' plan that keeps every
// Theorem 1 condition, in local mode through the amplification bound, and
// keeps the bounding simplex clear of every obstacle.
#pragma once

#include <Eigen/Core>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "continuum/config.hpp"
#include "continuum/obstacles.hpp"
#include "continuum/trajectory.hpp"

namespace continuum {

/// The single-vehicle deviation bound as a function of the plan's speed: a
/// measured envelope, linearly interpolated and made non-decreasing (a faster
/// plan never gets a smaller delta). Measured flying rest-to-rest quintics of
/// `segment_duration_s`; a segment shorter than that accelerates harder than
/// anything measured, so the designer never plans one.
struct Characterisation {
  std::vector<double> v_m_s;    ///< strictly increasing, first entry 0 (hover)
  std::vector<double> delta_m;  ///< local deviation bound at each speed (> 0)
  double segment_duration_s = 3.75;
  std::string source;

  /// Throws std::invalid_argument unless the table is as documented above.
  void validate() const;
  /// Upper envelope at speed v (0 <= v <= max_speed()); throws outside.
  double delta_at(double v_m_s) const;
  double max_speed() const { return v_m_s.back(); }
  /// Largest v <= max_speed() with delta_at(v) <= delta; -1 if even hover exceeds it.
  double speed_for(double delta) const;
};

/// The default: the pooled Table 1 sweep of this simulator (bench/paper_table1,
/// seeds 1-12, default cascade, derivative filter; docs/simulation.md section 6),
/// the maximum local deviation at v_max = 0, 0.25, 0.5, 0.75, 1 m/s.
Characterisation table1_characterisation();

/// One goal pose: a transform of the reference configuration about the
/// reference leaders' centroid c, as in docs/config.md
/// (r = c + t + R H S (r0 - c)); `rotate` and `shear` are 2-D only.
struct GoalPose {
  Eigen::VectorXd scale;      ///< per axis (n entries)
  double shear = 0.0;         ///< x += shear * y (2-D)
  double rotate_rad = 0.0;    ///< counter-clockwise (2-D)
  Eigen::VectorXd translate;  ///< m (n entries)
  double hold_s = 0.0;        ///< rest after arriving
  Eigen::MatrixXd Q() const;  ///< R H S
};

enum class DesignObjective { kMinTime, kMaxMargin };

struct Mission {
  int dimension = 2;
  double epsilon_m = 0.0;
  FollowerMode follower_mode = FollowerMode::kGlobal;
  std::vector<AgentSpec> agents;  ///< reference configuration as given
  Characterisation characterisation = table1_characterisation();
  std::vector<Obstacle> obstacles;
  std::vector<GoalPose> steps;  ///< flown in order, starting from the reference
  DesignObjective objective = DesignObjective::kMinTime;
  std::optional<double> max_duration_s;  ///< required for kMaxMargin
  /// Fixed scale of the reference about c, or nullopt: the smallest scale in
  /// [1, max_reference_scale] that lets every segment fly at >= min_speed_m_s.
  std::optional<double> reference_scale = 1.0;
  double max_reference_scale = 3.0;
  double min_speed_m_s = 0.0;
  /// A step's chord may dip below the interpolated pose's sigma_min by at most
  /// this before the step is split (rotations: the chord cuts the arc).
  double chord_tolerance = 0.005;
};

/// Why a segment flies as it does, or why no plan exists.
enum class Binding {
  kNone,
  kSpeedTable,       ///< the characterisation's highest measured speed
  kSegmentDuration,  ///< the characterisation's segment duration (acceleration envelope)
  kTheorem1,         ///< sigma_min(Q(t)) >= lambda_min
  kDeviationBudget,  ///< amplification x delta_l <= delta_max (containment/separation budget)
  kObstacle,         ///< the bounding simplex clear of an obstacle
  kTimeBudget,       ///< max_duration (max-margin objective)
  kMinSpeed,         ///< reference_scale auto: min_speed not reachable
};
const char* to_string(Binding b);

struct DesignedSegment {
  int step = 0;  ///< goal step (1-based) this segment belongs to
  double duration_s = 0.0;
  double peak_speed_m_s = 0.0;  ///< fastest agent at mid-segment
  double delta_l_m = 0.0;       ///< characterisation at that speed
  double sigma_min = 0.0;       ///< over the segment
  double lambda_min = 0.0;      ///< of the plan's delta_g
  double obstacle_clearance_m = std::numeric_limits<double>::infinity();  ///< bounding simplex
  std::string nearest_obstacle;
  Binding binding = Binding::kNone;
};

struct Design {
  bool feasible = false;
  Binding refused_by = Binding::kNone;
  double shortfall = 0.0;  ///< how far the refusing constraint is missed (its unit, see reason)
  std::string reason;      ///< one sentence; for a refusal, which constraint and by how much

  double reference_scale = 1.0;
  std::vector<AgentSpec> agents;  ///< the (scaled) reference configuration flown
  double amplification = 1.0;     ///< local mode: max_i sum_j |G_ij| (>= 1); global: 1
  double delta_max_m = 0.0;
  double v_max_m_s = 0.0;  ///< the plan's speed limit
  double delta_l_m = 0.0;  ///< characterisation at v_max
  double delta_g_m = 0.0;  ///< amplification x delta_l: the team's delta
  double lambda_min = 0.0;
  double min_sigma = 0.0;
  double min_clearance_m = std::numeric_limits<double>::infinity();
  Binding binding = Binding::kNone;  ///< what limits v_max
  PlanSpec plan;
  std::vector<DesignedSegment> segments;
  double duration_s = 0.0;
};

/// Designs the plan (docs/theory.md section 9). Never throws on an infeasible
/// mission (feasible = false with the reason); throws std::invalid_argument on
/// malformed input (bad team, characterisation or steps).
Design design_plan(const Mission& mission);

/// Smallest clearance of the bounding simplex (leading simplex of the plan's
/// leaders, facets moved out by D_l) to the obstacles over the plan, sampled
/// densely along every segment with the sampling slack subtracted (the
/// clearance is 1-Lipschitz in the vertices, so the result is a lower bound).
/// +infinity without obstacles. `nearest` (optional) receives the obstacle's name.
double plan_obstacle_clearance(const PlanTrajectory& plan, double D_l_m,
                               const std::vector<Obstacle>& obstacles,
                               std::string* nearest = nullptr);

}  // namespace continuum
