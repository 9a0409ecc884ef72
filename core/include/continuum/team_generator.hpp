// Generated teams: N agents in 2-D or 3-D, with their leading simplex, the
// followers' in-neighbour lists and a plan that satisfies Theorem 1, written as
// a team configuration (docs/config.md, docs/theory.md "Generated teams").
#pragma once

#include <cstdint>
#include <limits>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "continuum/config.hpp"

namespace continuum::teamgen {

enum class Layout { kHex, kGrid, kRandom };
enum class PlanKind {
  kContract,  ///< the paper's contract / square / expand flight, scaled to the team
  kRotate,    ///< contract to the lambda_min limit, turn 90 degrees about the centroid, expand
};

struct Options {
  int agents = 5;
  int dimension = 2;
  Layout layout = Layout::kHex;
  std::uint64_t seed = 1;   ///< random layout only
  double spacing_m = 2.0;   ///< nearest-neighbour distance of the reference configuration
  double epsilon_m = 0.28;  ///< team.epsilon
  double delta_m = 0.40;    ///< team.delta
  FollowerMode follower_mode = FollowerMode::kGlobal;
  /// Largest distance from a follower to any of its in-neighbours (m).
  double comm_radius_m = std::numeric_limits<double>::infinity();
  double min_weight = 0.05;  ///< every in-neighbour weight is at least this
  PlanKind plan = PlanKind::kContract;
  double altitude_m = 1.5;    ///< 2-D: team.altitude
  double min_height_m = 0.5;  ///< 3-D: team.min_height (ground clearance of every ball)
  /// Local mode: a spacing at which the propagated bound does not fit is widened to
  /// the smallest that fits (the comm radius kept), instead of refused. For a
  /// spacing nobody chose (continuum-team without --spacing).
  bool widen_spacing = false;
};

/// Why a team cannot be generated; `agent` names the follower concerned (0: none).
class GenerateError : public std::invalid_argument {
 public:
  GenerateError(const std::string& what, int agent = 0)
      : std::invalid_argument(what), agent_(agent) {}
  int agent() const { return agent_; }

 private:
  int agent_;
};

/// A team that can be built but whose local-communication bound does not fit
/// Theorem 1 (follower_mode local): `continuum-team` exits 1 on it. The message
/// says what would fit (spacing, comm radius, delta).
class UnfitError : public GenerateError {
 public:
  using GenerateError::GenerateError;
};

/// Layered in-neighbours for local mode (docs/theory.md section 8): followers
/// are placed one at a time, each listening only to agents placed before it
/// (so the graph is acyclic and A_i = 1 + sum_j w_ij A_j), the next being the
/// follower whose best admissible simplex (n+1 placed agents within
/// comm_radius_m containing it, every weight >= min_weight) gives the smallest
/// amplification; ties go to the lower id, then the shorter longest link.
/// The simplices tried contain the newest placed agent and n of the follower's
/// 3n + 3 nearest placed agents (the leaders always among them).
struct Layered {
  std::map<int, std::vector<int>> neighbours;  ///< follower -> ids, ascending
  std::map<int, double> amplification;         ///< every placed agent (leaders 1)
  std::vector<int> order;                      ///< followers in the order they were placed
  std::vector<int> unplaced;  ///< followers no admissible simplex reaches, ascending
};
Layered choose_layered_in_neighbours(const std::vector<AgentSpec>& agents, double comm_radius_m,
                                     double min_weight);

/// In-neighbour choice for one follower: n+1 agents within `comm_radius_m`
/// whose simplex contains `position` with every barycentric weight >=
/// min_weight. Among the admissible simplices it takes the one whose farthest
/// neighbour is nearest, then the one with the largest smallest weight, then
/// the lowest ids: deterministic. `candidates` maps id -> reference position
/// and must not contain the follower itself. The search tries the nearest
/// 3n + 4 candidates, then widens to 40, taking the `always` ids (the leaders,
/// which a follower on the team's hull needs) right after the nearest few.
/// Returns the ids in ascending order, or nothing when no simplex qualifies.
std::optional<std::vector<int>> choose_in_neighbours(
    const Eigen::VectorXd& position, const std::map<int, Eigen::VectorXd>& candidates,
    double comm_radius_m, double min_weight, const std::set<int>& always = {});

/// A team and what the generator knows about it.
struct Team {
  int dimension = 2;
  std::vector<AgentSpec> agents;  ///< leaders 1..n+1, then followers in layout order
  std::map<int, std::map<int, double>> weights;
  double min_weight = 0.0;              ///< smallest w_ij of any follower
  double max_link_m = 0.0;              ///< longest follower-to-in-neighbour distance
  std::map<int, double> amplification;  ///< local-comm bound per follower (local_comm.hpp)
  double max_amplification = 0.0;
  int depth = 0;  ///< longest shortest chain of in-neighbours from a follower to a leader
};

/// Completes and checks a team: followers without `neighbors` get them from
/// choose_in_neighbours (over every other agent); every follower's weights must
/// be >= min_weight and its links within comm_radius_m; every follower must be
/// reached from the leaders; I - W_FF must be non-singular (Formation).
/// Throws GenerateError naming the follower otherwise.
Team complete_team(int dimension, std::vector<AgentSpec> agents, double comm_radius_m,
                   double min_weight);

/// Everything `continuum-team generate` writes and reports.
struct Generated {
  Options options;
  Team team;
  TeamConfig config;  ///< the written YAML parsed back (what every tool will load)
  double lambda_min = 0.0;
  double sigma_min = 0.0;  ///< over the plan
  double sigma_min_time_s = 0.0;
  std::vector<double> waypoint_sigma_min;  ///< sigma_min(Q) at each waypoint
  double plan_scale = 1.0;                 ///< the contraction the plan flies at
  double min_height_m = 0.0;  ///< 3-D: lowest ball bottom over the plan (m); 2-D: altitude
  /// Local mode: team.delta as written, the largest propagated bound (m); 0 in global mode.
  double delta_g_m = 0.0;
  /// The spacing asked for, when widen_spacing widened it (options.spacing_m is the
  /// one used); 0 when the spacing is the one asked for.
  double requested_spacing_m = 0.0;
  std::string yaml;  ///< the complete, commented configuration
};

/// Generates a team. Throws GenerateError with the reason (N too small for
/// the dimension, a spacing at which the vehicles' balls or their deviation
/// bounds overlap, a comm radius too small for some follower, ...). The result
/// has passed parse_team_config and Theorem 1 for its plan. A team whose spacing
/// widen_spacing widened names command_line(options) with the spacing used in its
/// header, so that the command it names writes it again.
Generated generate(const Options& options, const std::string& command_line);

/// The command line that reproduces `options` (written into the YAML header).
std::string command_line(const Options& options);

}  // namespace continuum::teamgen
