// continuum-plan: answers, before anything flies, whether a team configuration
// satisfies Theorem 1 of Romano et al. over its whole plan, and designs plans
// that do (the mathematics is core's designer; this file only wires the CLI).
//   continuum-plan check CONFIG [--json] [--set key.path=value ...]
//   continuum-plan design MISSION -o TEAM.yaml [--json] [--max-margin] [--set ...]
// Exit status: 0 safe / designed (or Theorem 1 not applicable), 1 Theorem 1
// violated / no safe plan exists, 2 invalid input (file or command line),
// 3 internal error.
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "continuum/config.hpp"
#include "continuum/designer.hpp"
#include "continuum/formation.hpp"
#include "continuum/local_comm.hpp"
#include "continuum/mission.hpp"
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
  double obstacle_clearance_m =
      0.0;  ///< bounding simplex (D_l = delta + eps); +inf without obstacles
  std::string nearest_obstacle;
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
  r.obstacle_clearance_m = continuum::plan_obstacle_clearance(
      plan, cfg.team.delta_m + cfg.team.epsilon_m, cfg.obstacles, &r.nearest_obstacle);
  r.satisfied =
      r.t1->feasible && r.t1->lambda_min <= r.min_sv.value && r.obstacle_clearance_m >= 0.0;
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
     << c.team.delta_m << " m, " << (c.team.dimension == 3 ? "min_height " : "altitude ")
     << (c.team.dimension == 3 ? c.team.min_height_m : c.team.altitude_m) << " m, follower_mode "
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
  if (!c.obstacles.empty())
    os << "obstacles   " << c.obstacles.size()
       << "; bounding simplex (D_l = delta + eps) clearance " << r.obstacle_clearance_m
       << " m (nearest: " << r.nearest_obstacle << ")"
       << (r.obstacle_clearance_m >= 0.0 ? "" : "  VIOLATED: the bounding simplex touches it")
       << "\n";
  if (!t.feasible)
    os << "Theorem 1   VIOLATED: the reference configuration itself fails (lambda_min > 1 or "
          "delta_max <= 0)\n";
  else if (r.t1->lambda_min <= r.min_sv.value)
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
  j["obstacle_clearance_m"] = number(r.obstacle_clearance_m);
  j["plan_safe"] = r.satisfied;
  return j;
}

// ------------------------------------------------------------------ design

void print_design(const continuum::MissionFile& mf, const continuum::Design& d, std::ostream& os) {
  const auto& m = mf.mission;
  os << std::fixed << std::setprecision(4);
  os << "mission     " << mf.team.file << ": " << m.agents.size() << " agents, "
     << (m.follower_mode == continuum::FollowerMode::kLocal ? "local" : "global") << " followers, "
     << m.steps.size() << " steps, " << m.obstacles.size() << " obstacles\n";
  os << "delta(v)    " << m.characterisation.source << ":";
  for (std::size_t i = 0; i < m.characterisation.v_m_s.size(); ++i)
    os << " " << m.characterisation.v_m_s[i] << "->" << m.characterisation.delta_m[i];
  os << " (m/s -> m)\n";
  os << "reference   scale " << d.reference_scale << "; delta_max " << d.delta_max_m
     << " m; amplification " << d.amplification << "\n";
  if (!d.feasible) {
    os << "REFUSED     " << continuum::to_string(d.refused_by) << ": " << d.reason << "\n";
    return;
  }
  os << "plan        v_max " << d.v_max_m_s << " m/s (limited by "
     << continuum::to_string(d.binding) << "), delta_l " << d.delta_l_m << " m, delta_g "
     << d.delta_g_m << " m\n";
  os << "Theorem 1   lambda_min " << d.lambda_min << " <= sigma_min " << d.min_sigma << " (margin "
     << d.min_sigma - d.lambda_min << ")\n";
  if (!m.obstacles.empty())
    os << "obstacles   bounding simplex clearance " << d.min_clearance_m << " m\n";
  os << "duration    " << d.duration_s << " s, " << d.segments.size() << " segments\n";
  os << "  seg step   T (s)  v (m/s)  delta_l  sigma_min  margin  clearance  binding\n";
  for (std::size_t k = 0; k < d.segments.size(); ++k) {
    const auto& s = d.segments[k];
    os << "  " << std::setw(3) << k + 1 << " " << std::setw(4) << s.step << " " << std::setw(7)
       << s.duration_s << " " << std::setw(8) << s.peak_speed_m_s << " " << std::setw(8)
       << s.delta_l_m << " " << std::setw(10) << s.sigma_min << " " << std::setw(7)
       << s.sigma_min - s.lambda_min << " " << std::setw(10)
       << (std::isfinite(s.obstacle_clearance_m) ? s.obstacle_clearance_m : 0.0) << "  "
       << continuum::to_string(s.binding) << "\n";
  }
}

nlohmann::json design_json(const continuum::MissionFile& mf, const continuum::Design& d,
                           const std::string& output) {
  nlohmann::json j;
  j["mission"] = mf.team.file;
  j["feasible"] = d.feasible;
  j["reason"] = d.reason;
  j["refused_by"] =
      d.feasible ? nlohmann::json() : nlohmann::json(continuum::to_string(d.refused_by));
  j["shortfall"] = d.feasible ? nlohmann::json() : nlohmann::json(d.shortfall);
  j["reference_scale"] = d.reference_scale;
  j["amplification"] = d.amplification;
  j["delta_max"] = d.delta_max_m;
  if (!d.feasible) return j;
  j["output"] = output;
  j["v_max_m_s"] = d.v_max_m_s;
  j["delta_l"] = d.delta_l_m;
  j["delta_g"] = d.delta_g_m;
  j["lambda_min"] = d.lambda_min;
  j["min_singular_value"] = d.min_sigma;
  j["obstacle_clearance_m"] = number(d.min_clearance_m);
  j["binding"] = continuum::to_string(d.binding);
  j["duration_s"] = d.duration_s;
  double min_sep = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < d.agents.size(); ++a)
    for (std::size_t b = a + 1; b < d.agents.size(); ++b)
      min_sep = std::min(min_sep, (d.agents[a].position_m - d.agents[b].position_m).norm());
  j["reference_separation_m"] = min_sep;
  nlohmann::json segs = nlohmann::json::array();
  for (const auto& s : d.segments)
    segs.push_back({{"step", s.step},
                    {"duration_s", s.duration_s},
                    {"peak_speed_m_s", s.peak_speed_m_s},
                    {"delta_l", s.delta_l_m},
                    {"sigma_min", s.sigma_min},
                    {"lambda_min", s.lambda_min},
                    {"theorem1_margin", s.sigma_min - s.lambda_min},
                    {"obstacle_clearance_m", number(s.obstacle_clearance_m)},
                    {"nearest_obstacle", s.nearest_obstacle},
                    {"binding", continuum::to_string(s.binding)}});
  j["segments"] = segs;
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Checks continuum-deformation team configurations against Theorem 1, and designs "
      "plans that satisfy it."};
  app.require_subcommand(1);
  std::string file, output;
  bool json = false, max_margin = false;
  std::vector<std::string> overrides;
  CLI::App* check = app.add_subcommand(
      "check",
      "Validate CONFIG and check Theorem 1 over its plan (exit 0 safe, 1 violated, 2 invalid)");
  check->add_option("config", file, "team configuration (YAML)")->required();
  check->add_flag("--json", json, "print one JSON object instead of text");
  check->add_option("--set", overrides, "override a value: key.path=value (repeatable)")
      ->take_all()
      ->expected(1);
  CLI::App* design = app.add_subcommand(
      "design",
      "Design a safe plan for MISSION and write the team configuration (exit 0 designed, 1 no "
      "safe plan exists, 2 invalid)");
  design->add_option("mission", file, "mission file (YAML, docs/config.md)")->required();
  design->add_option("-o,--output", output, "team configuration to write")->required();
  design->add_flag("--json", json, "print one JSON object instead of text");
  design->add_flag("--max-margin", max_margin,
                   "maximise the margins within mission.max_duration instead of minimising time");
  design->add_option("--set", overrides, "override a mission value: key.path=value (repeatable)")
      ->take_all()
      ->expected(1);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitSafe : kExitInvalid;
  }

  try {
    if (design->parsed()) {
      continuum::MissionFile mf = continuum::load_mission(file, overrides);
      if (max_margin) {
        if (!mf.mission.max_duration_s) {
          std::cerr << "continuum-plan: --max-margin needs mission.max_duration (s)\n";
          return kExitInvalid;
        }
        mf.mission.objective = continuum::DesignObjective::kMaxMargin;
      }
      continuum::Design d;
      try {
        d = continuum::design_plan(mf.mission);
      } catch (const std::invalid_argument& e) {
        std::cerr << "continuum-plan: " << file << ": " << e.what() << "\n";
        return kExitInvalid;
      }
      if (d.feasible) {
        std::ostringstream header;
        header << "Designed by continuum-plan design from " << file << ".\n"
               << d.reason << "; flight " << d.duration_s << " s.\n"
               << "Check it with: continuum-plan check " << output;
        std::ofstream out(output);
        out << continuum::designed_config_yaml(mf, d, header.str());
        if (!out) {
          std::cerr << "continuum-plan: cannot write " << output << "\n";
          return kExitInvalid;
        }
      }
      if (json)
        std::cout << design_json(mf, d, output).dump(2) << "\n";
      else
        print_design(mf, d, std::cout);
      if (!d.feasible) {
        std::cerr << "continuum-plan: no safe plan: " << continuum::to_string(d.refused_by) << ": "
                  << d.reason << "\n";
        return kExitViolated;
      }
      return kExitSafe;
    }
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
