// continuum-plan's library: the pre-flight check of a team against Theorem 1
// over its whole plan (what `continuum-plan check` prints, as text or JSON),
// and the report of a designed plan (`continuum-plan design`). The
// mathematics is core's (formation, designer, local_comm, safety); this
// library gathers its figures into one report. The CLI (main.cpp) and the
// Python module (python/) print the same report.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "continuum/config.hpp"
#include "continuum/designer.hpp"
#include "continuum/local_comm.hpp"
#include "continuum/mission.hpp"
#include "continuum/safety.hpp"
#include "continuum/trajectory.hpp"

namespace continuum::plan {

/// Exit statuses of continuum-plan.
inline constexpr int kExitSafe = 0;
inline constexpr int kExitViolated = 1;
inline constexpr int kExitInvalid = 2;
inline constexpr int kExitInternal = 3;

struct Edge {
  int a = 0, b = 0;
  double length_m = 0.0;
};

// Everything `check` reports. Formation quantities are empty for the
// single-vehicle team, to which Theorem 1 does not apply.
struct Report {
  const TeamConfig* cfg = nullptr;
  double duration_s = 0.0;
  std::vector<double> waypoint_times_s;
  std::vector<std::vector<double>> segment_lengths_m;  ///< [segment][leader], leader order
  std::optional<continuum::Theorem1> t1;
  std::map<int, std::map<int, double>> weights;
  continuum::PlanTrajectory::MinSingular min_sv;
  std::vector<Edge> tightest_edges;
  continuum::LocalCommBound local;
  /// follower_mode local: Theorem 1 with the per-agent bounds the local
  /// deviation delta_l allows (docs/theory.md section 6); it decides the verdict.
  std::optional<continuum::LocalTheorem1> lt;
  std::vector<int> unsafe_followers;  ///< followers whose bound exceeds what Theorem 1 leaves them
  double worst_excess_m = 0.0;        ///< largest such excess (<= 0 when every follower fits)
  int worst_follower = 0;
  double fit_delta_l_m = 0.0;        ///< the largest delta_l that fits at sigma_min
  double fit_reference_scale = 1.0;  ///< the reference scaled by this fits at delta_l
  double fit_amplification = 0.0;    ///< every follower's amplification capped at this fits
  double obstacle_clearance_m =
      0.0;  ///< bounding simplex (D_l = delta + eps); +inf without obstacles
  std::string nearest_obstacle;
  bool satisfied = true;
};

/// Every figure of `continuum-plan check` for `cfg` (which must outlive the report).
Report analyse(const TeamConfig& cfg);
/// The check as text, as `continuum-plan check` prints it.
void print_text(const Report& r, std::ostream& os);
/// The check as `continuum-plan check --json` prints it.
nlohmann::json to_json(const Report& r);

/// The designed plan as `continuum-plan design` prints it.
void print_design(const MissionFile& mf, const Design& d, std::ostream& os);
/// `continuum-plan design --json`; `output` is where the team configuration went.
nlohmann::json design_json(const MissionFile& mf, const Design& d, const std::string& output);
/// The comment at the top of a designed team configuration.
std::string design_header(const std::string& mission_file, const Design& d,
                          const std::string& output);

}  // namespace continuum::plan
