// continuum-team: generates a team configuration of N agents in 2-D or 3-D
// that `continuum-plan check` accepts (library: core/team_generator.hpp).
//   continuum-team generate --agents N [--dimension 2|3] [...] [-o FILE] [--json]
// Exit status: 0 written, 1 follower_mode local and no layered team within the
// options fits Theorem 1 with its propagated bound (the message says what
// would), 2 the team cannot be generated or bad command line.
#include <CLI/CLI.hpp>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "continuum/team_generator.hpp"

namespace {

namespace tg = continuum::teamgen;
constexpr int kExitOk = 0;
constexpr int kExitUnfit = 1;
constexpr int kExitInvalid = 2;

nlohmann::json report(const tg::Generated& g, const std::string& file) {
  nlohmann::json j;
  j["file"] = file;
  j["command"] = tg::command_line(g.options);
  j["agents"] = g.options.agents;
  j["dimension"] = g.options.dimension;
  j["leaders"] = g.config.leader_ids();
  j["followers"] = g.config.follower_ids();
  nlohmann::json nb = nlohmann::json::object(), w = nlohmann::json::object(),
                 amp = nlohmann::json::object();
  for (const auto& a : g.team.agents)
    if (a.role == continuum::Role::kFollower) nb[std::to_string(a.id)] = a.neighbors;
  for (const auto& [f, row] : g.team.weights)
    for (const auto& [n, v] : row) w[std::to_string(f)][std::to_string(n)] = v;
  for (const auto& [f, a] : g.team.amplification) amp[std::to_string(f)] = a;
  j["in_neighbours"] = nb;
  j["weights"] = w;
  j["min_weight"] = g.team.min_weight;
  j["longest_link_m"] = g.team.max_link_m;
  j["graph_depth"] = g.team.depth;
  j["local_comm_amplification_per_follower"] = amp;
  j["local_comm_amplification"] = g.team.max_amplification;
  j["lambda_min"] = g.lambda_min;
  j["plan_scale"] = g.plan_scale;
  j["min_singular_value"] = g.sigma_min;
  j["min_singular_value_time"] = g.sigma_min_time_s;
  j["waypoint_min_singular_values"] = g.waypoint_sigma_min;
  if (g.options.dimension == 3) j["lowest_ball_m"] = g.min_height_m;
  if (g.options.follower_mode == continuum::FollowerMode::kLocal) {
    j["delta_local"] = g.options.delta_m;
    j["delta"] = g.delta_g_m;
  }
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "Generates continuum-deformation teams: leaders, in-neighbours, weights and a plan "
      "that satisfies Theorem 1, as a team configuration (docs/config.md)."};
  app.require_subcommand(1);
  tg::Options o;
  std::string out, layout = "hex", mode = "global", plan = "contract";
  bool json = false;
  CLI::App* gen = app.add_subcommand("generate", "Write a generated team configuration");
  gen->add_option("--agents", o.agents, "number of agents N (>= dimension + 1)")->required();
  gen->add_option("--dimension", o.dimension, "2 (three leaders) or 3 (four leaders)")
      ->capture_default_str();
  gen->add_option("--layout", layout,
                  "followers' reference layout: hex (hexagonal / face-centred cubic), grid, "
                  "random")
      ->capture_default_str();
  gen->add_option("--seed", o.seed, "seed of the random layout")->capture_default_str();
  gen->add_option("--spacing", o.spacing_m,
                  "m: nearest-neighbour distance in the reference configuration")
      ->capture_default_str();
  gen->add_option("--epsilon", o.epsilon_m, "m: team.epsilon")->capture_default_str();
  gen->add_option("--delta", o.delta_m,
                  "m: team.delta; with --follower-mode local, team.delta_local (each vehicle's "
                  "bound on its local deviation) and team.delta is the propagated bound")
      ->capture_default_str();
  gen->add_option("--follower-mode", mode, "team.follower_mode: local or global")
      ->capture_default_str();
  gen->add_option("--comm-radius", o.comm_radius_m,
                  "m: the largest in-neighbour distance a follower may have (default unlimited)");
  gen->add_option("--min-weight", o.min_weight, "smallest in-neighbour weight allowed")
      ->capture_default_str();
  gen->add_option("--plan", plan,
                  "contract (the paper's contract / square / expand, scaled) or rotate (90 "
                  "degrees about the centroid at the lambda_min limit)")
      ->capture_default_str();
  gen->add_option("--altitude", o.altitude_m, "m: team.altitude (2-D)")->capture_default_str();
  gen->add_option("--min-height", o.min_height_m, "m: team.min_height (3-D)")
      ->capture_default_str();
  gen->add_option("-o,--output", out, "file to write (default: standard output)");
  gen->add_flag("--json", json,
                "print what was chosen (leaders, in-neighbours, weights, amplification, "
                "lambda_min, sigma_min along the plan) as JSON; needs -o");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitInvalid;
  }
  const auto bad = [](const std::string& m) {
    std::cerr << "continuum-team: " << m << "\n";
    return kExitInvalid;
  };
  if (layout == "hex")
    o.layout = tg::Layout::kHex;
  else if (layout == "grid")
    o.layout = tg::Layout::kGrid;
  else if (layout == "random")
    o.layout = tg::Layout::kRandom;
  else
    return bad("--layout must be hex, grid or random, found '" + layout + "'");
  if (mode == "global")
    o.follower_mode = continuum::FollowerMode::kGlobal;
  else if (mode == "local")
    o.follower_mode = continuum::FollowerMode::kLocal;
  else
    return bad("--follower-mode must be local or global, found '" + mode + "'");
  if (plan == "contract")
    o.plan = tg::PlanKind::kContract;
  else if (plan == "rotate")
    o.plan = tg::PlanKind::kRotate;
  else
    return bad("--plan must be contract or rotate, found '" + plan + "'");
  if (json && out.empty()) return bad("--json reports on standard output: give the team -o FILE");
  o.widen_spacing = gen->count("--spacing") == 0;

  try {
    const tg::Generated g = tg::generate(o, tg::command_line(o));
    if (g.requested_spacing_m > 0.0)
      std::cerr << "continuum-team: local mode: the propagated bound does not fit at the default "
                   "spacing of "
                << g.requested_spacing_m << " m; widened to " << g.options.spacing_m
                << " m, the smallest that fits (--spacing chooses another)\n";
    if (out.empty()) {
      std::cout << g.yaml;
    } else {
      std::ofstream f(out);
      f << g.yaml;
      f.close();
      if (!f) return bad("cannot write " + out);
    }
    if (json) std::cout << report(g, out).dump(2) << "\n";
    return kExitOk;
  } catch (const tg::UnfitError& e) {
    std::cerr << "continuum-team: " << e.what() << "\n";
    return kExitUnfit;
  } catch (const tg::GenerateError& e) {
    return bad(e.what());
  }
}
