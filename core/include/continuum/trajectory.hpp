// The leaders' plan (Romano et al., Section III): straight lines between
// waypoints, each flown with a rest-to-rest quintic, then a rest.
#pragma once

#include <Eigen/Core>
#include <vector>

#include "continuum/config.hpp"
#include "continuum/formation.hpp"

namespace continuum {

/// Rest-to-rest quintic from p0 to pf over [0, T]: p(t) = p0 + s(t/T)(pf - p0)
/// with s(u) = 10u^3 - 15u^4 + 6u^5, so velocity and acceleration vanish at both
/// ends (the paper's six boundary conditions). Vector-valued (use size 1 for
/// 1-D). Outside [0, T] the profile is clamped: p0 / pf with zero velocity and
/// acceleration.
struct Quintic {
  Eigen::VectorXd p0;
  Eigen::VectorXd pf;
  double T = 1.0;  ///< s, > 0

  Quintic() = default;
  /// Throws std::invalid_argument if T <= 0 (or not finite) or sizes differ.
  Quintic(Eigen::VectorXd p0, Eigen::VectorXd pf, double T);

  /// The paper's variant: the profile whose speed at T/2 is v_max along
  /// direction_unit (normalised here), so its length is L = 8 v_max T / 15
  /// (v_max = 0.5 m/s, T = 3.75 s gives 1 m). v_max = 0 holds p0 (direction may
  /// then be zero). Throws std::invalid_argument if v_max < 0, or v_max > 0 with
  /// a zero direction, or T <= 0.
  static Quintic midpoint_speed(const Eigen::VectorXd& p0, const Eigen::VectorXd& direction_unit,
                                double v_max_m_s, double T);

  /// The blend s(u) and its derivatives ds/du, d2s/du2, for u clamped to [0, 1].
  static double blend(double u);
  static double blend_rate(double u);
  static double blend_accel(double u);

  Eigen::VectorXd position(double t) const;      ///< m
  Eigen::VectorXd velocity(double t) const;      ///< m/s
  Eigen::VectorXd acceleration(double t) const;  ///< m/s^2
  double length() const;                         ///< |pf - p0| (m)
  double peak_speed() const;                     ///< 15/8 L / T, reached at T/2 (m/s)
  /// The duration T (s) whose quintic over length_m peaks at peak_speed_m_s.
  static double duration_for_peak_speed(double length_m, double peak_speed_m_s);
};

/// The leaders' flight from a PlanSpec. Timeline (t = 0 at the first waypoint):
/// rest hold_s of waypoint 0, then for each later waypoint k a segment of
/// duration_s (falls back to plan.segment_duration_s when the waypoint's
/// duration_s is 0), then rest hold_s of waypoint k. Segment k moves every
/// leader in a straight line with a rest-to-rest quintic.
///
/// With plan.v_max_m_s set, segment k uses Quintic::midpoint_speed: each leader
/// moves L = 8 v_max T / 15 along its own direction from waypoint k-1 to
/// waypoint k, starting from where the previous segment actually ended; a
/// leader whose two waypoint positions coincide holds. The waypoints then give
/// only directions; the resolved end points are segment_end_positions().
///
/// Affine quantities are relative to the reference P0 (Q = I, d = 0 at P0). A
/// plan with fewer or more than n+1 leaders (e.g. a single vehicle) evaluates
/// positions, velocities and accelerations, but affine(), affine_rate() and
/// min_singular_value() throw std::logic_error (no transformation is defined).
class PlanTrajectory {
 public:
  /// leader_ids: leaders in the row order of P0 and of every returned matrix.
  /// P0: rows = leaders' reference positions (leader_ids.size() x n).
  /// Throws std::invalid_argument if the plan has no waypoint, a waypoint lacks
  /// a leader or has a position of the wrong size, a duration is not positive
  /// and finite, a hold is negative, or v_max_m_s is negative.
  PlanTrajectory(const PlanSpec& plan, std::vector<int> leader_ids, Eigen::MatrixXd P0);
  PlanTrajectory(const PlanSpec& plan, const Formation& formation);

  int dimension() const { return static_cast<int>(P0_.cols()); }
  const std::vector<int>& leader_ids() const { return ids_; }
  bool has_affine() const { return affine_ok_; }

  double duration_s() const;  ///< total: holds and segments
  /// Arrival time at each waypoint (waypoint 0: 0), one per waypoint.
  const std::vector<double>& waypoint_times() const { return arrive_; }
  /// Resolved leader positions at the end of each waypoint (rows in leader
  /// order); equal to the PlanSpec's positions unless v_max_m_s is set.
  const std::vector<Eigen::MatrixXd>& segment_end_positions() const { return ends_; }
  /// Index k >= 1 of the segment flying into waypoint k if t lies in its
  /// motion interval [arrive_k - T_k, arrive_k); otherwise -1 (at rest, before
  /// the start or after the end).
  int segment_index(double t) const;

  /// Rows in leader_ids() order; t is clamped to [0, duration_s()].
  Eigen::MatrixXd leader_positions(double t) const;      ///< m
  Eigen::MatrixXd leader_velocities(double t) const;     ///< m/s
  Eigen::MatrixXd leader_accelerations(double t) const;  ///< m/s^2

  /// Q(t), d(t) with P(t) = rows of Q r_i,0 + d.
  Affine affine(double t) const;
  /// dQ/dt, dd/dt: the followers' feed-forward velocity is Qdot r_0 + ddot.
  Affine affine_rate(double t) const;

  struct MinSingular {
    double value = 0.0;   ///< min over the flight of the smallest singular value of Q(t)
    double time_s = 0.0;  ///< where it occurs
  };
  /// Evaluated along the segments, not only at waypoints: under rotation Q can
  /// approach singularity between two well-conditioned waypoints. Each segment
  /// is sampled densely (kMinSingularSamples points) and the best sample is
  /// refined by golden-section search on its bracketing interval.
  MinSingular min_singular_value() const;
  static constexpr int kMinSingularSamples = 200;

 private:
  struct Segment {
    double t_start = 0.0;  // motion start (end of the previous hold)
    double T = 0.0;
    Eigen::MatrixXd from, to;  // leader rows
  };
  // Where t (clamped) falls: the moving segment and the time into it, or
  // nullptr and the waypoint the leaders rest at.
  const Segment* locate(double t, double* tau, int* rest_waypoint) const;
  Affine affine_of(const Eigen::MatrixXd& P) const;  // linear map; requires affine_ok_

  std::vector<int> ids_;
  Eigen::MatrixXd P0_;
  bool affine_ok_ = false;
  Eigen::MatrixXd affine_inv_;  // [I_n (x) P0, I_n (x) 1]^{-1} when affine_ok_
  std::vector<double> arrive_;
  std::vector<double> depart_;  // end of hold at each waypoint
  std::vector<Eigen::MatrixXd> ends_;
  std::vector<Segment> segs_;  // segs_[k-1] flies into waypoint k
};

}  // namespace continuum
