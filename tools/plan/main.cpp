// continuum-plan: answers, before anything flies, whether a team configuration
// satisfies Theorem 1 of Romano et al. over its whole plan.
//   continuum-plan check CONFIG [--json] [--set key.path=value ...]
// Exit status: 0 safe (or Theorem 1 not applicable), 1 Theorem 1 violated,
// 2 invalid input (configuration or command line), 3 internal error.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "continuum/config.hpp"
#include "continuum/formation.hpp"
#include "continuum/local_comm.hpp"
#include "continuum/safety.hpp"
#include "continuum/trajectory.hpp"

namespace {

using continuum::TeamConfig;

constexpr int kExitSafe = 0;
constexpr int kExitViolated = 1;
constexpr int kExitInvalid = 2;
constexpr int kExitInternal = 3;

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
  bool satisfied = true;
};

Report analyse(const TeamConfig& cfg) {
  Report r;
  r.cfg = &cfg;
  const std::vector<int> leaders = cfg.leader_ids();
  const continuum::PlanTrajectory plan(cfg.plan, leaders, cfg.leader_reference());
  r.duration_s = plan.duration_s();
  r.waypoint_times_s = plan.waypoint_times();
  const auto& ends = plan.segment_end_positions();
  for (std::size_t k = 1; k < ends.size(); ++k) {
    std::vector<double> len;
    for (Eigen::Index i = 0; i < ends[k].rows(); ++i)
      len.push_back((ends[k].row(i) - ends[k - 1].row(i)).norm());
    r.segment_lengths_m.push_back(len);
  }
  if (cfg.single_vehicle()) return r;

  const continuum::Formation f(cfg);
  r.t1 = continuum::theorem1(f, cfg.team.epsilon_m, cfg.team.delta_m);
  r.weights = f.weights();
  r.min_sv = plan.min_singular_value();
  const Eigen::MatrixXd P = plan.leader_positions(r.min_sv.time_s);
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    for (Eigen::Index j = i + 1; j < P.rows(); ++j)
      r.tightest_edges.push_back({leaders[i], leaders[j], (P.row(i) - P.row(j)).norm()});
  r.local = continuum::local_comm_bound(f);
  r.satisfied = r.t1->feasible && r.t1->lambda_min <= r.min_sv.value;
  return r;
}

std::string ids(const std::vector<int>& v) {
  std::string s;
  for (int id : v) s += (s.empty() ? "" : ", ") + std::to_string(id);
  return s.empty() ? "none" : s;
}

void print_text(const Report& r, std::ostream& os) {
  const TeamConfig& c = *r.cfg;
  os << std::fixed << std::setprecision(4);
  os << "config      " << c.file << " (fingerprint " << continuum::fingerprint_hex(c.fingerprint)
     << ")\n";
  os << "team        " << c.agents.size() << (c.agents.size() == 1 ? " agent" : " agents")
     << ", dimension " << c.team.dimension << "; leaders " << ids(c.leader_ids()) << "; followers "
     << ids(c.follower_ids()) << "\n            epsilon " << c.team.epsilon_m << " m, delta "
     << c.team.delta_m << " m, altitude " << c.team.altitude_m << " m, follower_mode "
     << (c.team.follower_mode == continuum::FollowerMode::kGlobal ? "global" : "local") << "\n";
  os << "plan        " << c.plan.waypoints.size() << " waypoints, " << r.duration_s << " s";
  if (c.plan.v_max_m_s) os << ", midpoint-speed variant v_max " << *c.plan.v_max_m_s << " m/s";
  os << "\n";
  for (std::size_t k = 0; k < r.segment_lengths_m.size(); ++k) {
    os << "  segment " << k + 1 << " -> waypoint " << k + 1 << " (arrive "
       << r.waypoint_times_s[k + 1] << " s): leader travel";
    for (double l : r.segment_lengths_m[k]) os << " " << l;
    os << " m\n";
  }
  if (!r.t1) {
    os << "Theorem 1   not applicable: a single-vehicle team has no leading triangle and no "
          "followers\n";
    return;
  }
  const auto& t = *r.t1;
  os << "D_s         " << t.D_s << " m  (min separation at t0)\n";
  os << "D_b         " << t.D_b << " m  (min follower distance to the leading simplex boundary)\n";
  os << "delta_max   " << t.delta_max << " m  (min{(D_s - 2 eps)/2, D_b - eps})\n";
  os << "lambda_min  " << t.lambda_min << "  ((delta + eps) / (delta_max + eps))\n";
  os << "weights\n";
  for (const auto& [fid, row] : r.weights) {
    os << "  follower " << fid << ":";
    for (const auto& [nid, w] : row) os << "  w_" << fid << "," << nid << " = " << w;
    os << "\n";
  }
  os << "sigma_min   " << r.min_sv.value << " at t = " << r.min_sv.time_s
     << " s  (smallest singular value of Q over the plan)\n";
  os << "edges      ";
  for (const auto& e : r.tightest_edges)
    os << "  " << e.a << "-" << e.b << " " << e.length_m << " m";
  os << "  (leader edges at that time)\n";
  os << "local comm  amplification " << r.local.max_amplification;
  for (const auto& [fid, a] : r.local.amplification)
    os << "  (follower " << fid << ": " << a << ")";
  os << "\n            global-deviation bound " << r.local.max_amplification
     << " x delta = " << r.local.max_amplification * c.team.delta_m << " m\n";
  if (c.team.follower_mode == continuum::FollowerMode::kLocal)
    os << "            follower_mode local: Theorem 1 holds for the global deviation only if it "
          "stays within delta; rerun with --set team.delta=<bound> to check the worst case\n";
  if (!t.feasible)
    os << "Theorem 1   VIOLATED: the reference configuration itself fails (lambda_min > 1 or "
          "delta_max <= 0)\n";
  else if (r.satisfied)
    os << "Theorem 1   satisfied: lambda_min " << t.lambda_min << " <= sigma_min " << r.min_sv.value
       << "\n";
  else
    os << "Theorem 1   VIOLATED: lambda_min " << t.lambda_min << " > sigma_min " << r.min_sv.value
       << " at t = " << r.min_sv.time_s << " s\n";
}

// JSON has no infinity; an unbounded quantity (D_b with no followers) is null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

nlohmann::json to_json(const Report& r) {
  const TeamConfig& c = *r.cfg;
  nlohmann::json j;
  j["file"] = c.file;
  j["fingerprint"] = continuum::fingerprint_hex(c.fingerprint);
  j["dimension"] = c.team.dimension;
  j["epsilon"] = c.team.epsilon_m;
  j["delta"] = c.team.delta_m;
  j["follower_mode"] =
      c.team.follower_mode == continuum::FollowerMode::kGlobal ? "global" : "local";
  j["leaders"] = c.leader_ids();
  j["followers"] = c.follower_ids();
  j["plan_duration_s"] = r.duration_s;
  j["waypoint_times_s"] = r.waypoint_times_s;
  j["segment_lengths_m"] = r.segment_lengths_m;
  j["theorem1_applicable"] = r.t1.has_value();
  if (!r.t1) {
    for (const char* k : {"D_s", "D_b", "D_l", "delta_max", "lambda_min", "min_singular_value",
                          "min_singular_value_time", "theorem1_satisfied",
                          "local_comm_amplification", "local_comm_global_deviation_bound"})
      j[k] = nullptr;
    j["weights"] = nlohmann::json::object();
    j["local_comm_amplification_per_follower"] = nlohmann::json::object();
    j["tightest_leader_edges"] = nlohmann::json::array();
    return j;
  }
  const auto& t = *r.t1;
  j["D_s"] = number(t.D_s);
  j["D_b"] = number(t.D_b);
  j["D_l"] = number(t.D_l);
  j["delta_max"] = number(t.delta_max);
  j["lambda_min"] = number(t.lambda_min);
  j["reference_feasible"] = t.feasible;
  nlohmann::json w = nlohmann::json::object();
  for (const auto& [fid, row] : r.weights)
    for (const auto& [nid, v] : row) w[std::to_string(fid)][std::to_string(nid)] = v;
  j["weights"] = w;
  j["min_singular_value"] = r.min_sv.value;
  j["min_singular_value_time"] = r.min_sv.time_s;
  j["theorem1_satisfied"] = r.satisfied;
  nlohmann::json edges = nlohmann::json::array();
  for (const auto& e : r.tightest_edges)
    edges.push_back({{"from", e.a}, {"to", e.b}, {"length_m", e.length_m}});
  j["tightest_leader_edges"] = edges;
  nlohmann::json amp = nlohmann::json::object();
  for (const auto& [fid, a] : r.local.amplification) amp[std::to_string(fid)] = a;
  j["local_comm_amplification_per_follower"] = amp;
  j["local_comm_amplification"] = r.local.max_amplification;
  j["local_comm_global_deviation_bound"] = r.local.max_amplification * c.team.delta_m;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Checks continuum-deformation team configurations against Theorem 1."};
  app.require_subcommand(1);
  std::string file;
  bool json = false;
  std::vector<std::string> overrides;
  CLI::App* check = app.add_subcommand(
      "check",
      "Validate CONFIG and check Theorem 1 over its plan (exit 0 safe, 1 violated, 2 invalid)");
  check->add_option("config", file, "team configuration (YAML)")->required();
  check->add_flag("--json", json, "print one JSON object instead of text");
  check->add_option("--set", overrides, "override a value: key.path=value (repeatable)")
      ->take_all()
      ->expected(1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitSafe : kExitInvalid;
  }

  try {
    const TeamConfig cfg = continuum::load_team_config(file, overrides);
    const Report r = analyse(cfg);
    if (json)
      std::cout << to_json(r).dump(2) << "\n";
    else
      print_text(r, std::cout);
    return r.satisfied ? kExitSafe : kExitViolated;
  } catch (const continuum::yaml::ConfigError& e) {
    std::cerr << "continuum-plan: " << e.what() << "\n";
    return kExitInvalid;
  } catch (const std::exception& e) {
    std::cerr << "continuum-plan: internal error: " << e.what() << "\n";
    return kExitInternal;
  }
}
