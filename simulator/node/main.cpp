// continuum-sim: the shared physics simulator process.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "continuum/dds/grants.hpp"
#include "continuum/node/preamble.hpp"
#include "sim_node.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }

// The run's statistics, as --json and --stats-file give them (docs/simulation.md).
nlohmann::json stats_json(const continuum::sim::SimStats& s, const continuum::TeamConfig& cfg,
                          const continuum::sim::SimNodeOptions& opt) {
  nlohmann::json j;
  j["sim_time_s"] = s.sim_time_s;
  j["wall_time_s"] = s.wall_time_s;
  j["real_time_factor"] = s.wall_time_s > 0 ? s.sim_time_s / s.wall_time_s : 0.0;
  j["ticks"] = s.ticks;
  j["exchanges"] = s.exchanges;
  j["vehicle_interface"] = continuum::to_string(cfg.vehicle.interface);
  j["rejected_setpoints"] = nlohmann::json::object();
  for (const auto& [id, n] : s.rejected_setpoints) j["rejected_setpoints"][std::to_string(id)] = n;
  j["late_commands"] = s.late_commands;
  j["contacts"] = s.contacts;
  j["crashes"] = s.crashes;
  j["mode"] = opt.time_mode == continuum::TimeMode::kRealtime ? "realtime" : "lockstep";
  for (const auto& [id, n] : s.mocap_lost) j["mocap_lost"][std::to_string(id)] = n;
  j["unresponsive"] = s.unresponsive;
  j["lost_agents"] = nlohmann::json::object();
  for (const auto& [id, t] : s.lost_agents) j["lost_agents"][std::to_string(id)] = t;
  j["sensor_deadlines_missed"] = s.sensor_deadlines_missed;
  j["command_deadlines_missed"] = nlohmann::json::object();
  for (const auto& [id, n] : s.command_deadlines_missed)
    j["command_deadlines_missed"][std::to_string(id)] = n;
  j["command_timeouts"] = nlohmann::json::object();
  for (const auto& [id, n] : s.command_timeouts) j["command_timeouts"][std::to_string(id)] = n;
  j["flight_done"] = s.flight_done;
  if (!s.faults.empty()) {
    j["faults"] = nlohmann::json::array();
    for (const auto& f : s.faults)
      j["faults"].push_back({{"fault", f.spec}, {"tick", f.tick}, {"time_s", f.time_s}});
  }
  if (s.fault_hold_timed_out) j["fault_hold_timed_out"] = true;
  if (!s.roundtrip_us.empty()) {
    auto q = s.roundtrip_us;
    std::sort(q.begin(), q.end());
    j["tick_roundtrip_us"] = {
        {"p50", q[q.size() / 2]}, {"p99", q[q.size() * 99 / 100]}, {"max", q.back()}};
  }
  return j;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "continuum-sim: simulates every vehicle of a team and serves their sensors over DDS"};
  continuum::node::CommonOptions common;
  continuum::node::add_common_options(app, common);
  continuum::sim::SimNodeOptions opt;
  std::string stats_file;
  bool json = false;
  app.add_flag_callback(
      "--realtime", [&opt] { opt.time_mode = continuum::TimeMode::kRealtime; },
      "pace ticks by the wall clock (default: lockstep); the agents need --realtime too");
  app.add_option("--max-sim-time", opt.max_sim_time_s,
                 "stop at this simulated time (s); 0: run until stopped")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--lockstep-timeout", opt.lockstep_timeout_s,
                 "wall time (s) a vehicle may take to answer one tick in lockstep")
      ->check(CLI::PositiveNumber);
  app.add_option("--truth-readers", opt.truth_readers,
                 "ground-truth readers (e.g. the monitor) to wait for before the first tick, "
                 "so none misses the start (default: 0)")
      ->check(CLI::NonNegativeNumber);
  std::vector<std::string> fault_specs;
  app.add_option("--fault", fault_specs,
                 "inject KIND@T[:AGENT] at simulated time T (repeatable; continuum-launch "
                 "--fault acts on it, docs/reliability.md)")
      ->allow_extra_args(false);
  app.add_flag("--launcher-evidence", opt.launcher_evidence,
               "the launcher started every agent and reports their ends: in lockstep no "
               "wall-clock rule takes an agent for lost");
  app.add_option("--stats-file", stats_file, "write the run's statistics (JSON) here at exit");
  app.add_flag("--json", json, "print the run's statistics as JSON on stdout at exit");
  auto pre = continuum::node::start(app, argc, argv, "continuum-sim", common,
                                    [](const auto&) { return continuum::dds::kSimIdentity; });
  if (!pre.config) return pre.exit_status;
  const continuum::TeamConfig& cfg = *pre.config;
  try {
    for (const auto& f : fault_specs) opt.faults.push_back(continuum::parse_fault(f));
  } catch (const continuum::FaultSpecError& e) {
    std::fprintf(stderr, "continuum-sim: %s\n", e.what());
    return 2;
  }
  std::vector<int> agent_ids;
  for (const auto& a : cfg.agents) agent_ids.push_back(a.id);
  if (const std::string bad = continuum::check_faults(opt.faults, agent_ids); !bad.empty()) {
    std::fprintf(stderr, "continuum-sim: %s\n", bad.c_str());
    return 2;
  }
  opt.domain_id = common.domain;
  opt.security_dir = common.security;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);

  bool ok = false;
  continuum::sim::SimStats s;
  try {
    continuum::sim::SimNode node(cfg, opt);
    ok = node.run(g_stop);
    s = node.stats();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "continuum-sim: %s\n", e.what());
    return 1;
  }
  const nlohmann::json j = stats_json(s, cfg, opt);
  if (!stats_file.empty()) {
    std::ofstream out(stats_file);
    out << j.dump(2) << "\n";
    if (!out) std::fprintf(stderr, "continuum-sim: cannot write %s\n", stats_file.c_str());
  }
  if (json) std::printf("%s\n", j.dump().c_str());
  if (ok && !s.flight_done && !g_stop.load() && opt.max_sim_time_s > 0 &&
      s.sim_time_s >= opt.max_sim_time_s) {
    std::fprintf(stderr,
                 "continuum-sim: sim-time limit %.3f s reached before every vehicle reported its "
                 "flight done\n",
                 opt.max_sim_time_s);
    return 1;
  }
  if (!ok && s.fault_hold_timed_out) return 1;
  if (!ok) {
    std::string ids;
    for (int id : s.unresponsive) ids += " " + std::to_string(id);
    std::fprintf(stderr, "continuum-sim: agent(s)%s stopped answering at tick %llu (t = %.3f s)\n",
                 ids.c_str(), static_cast<unsigned long long>(s.ticks), s.sim_time_s);
    return 1;
  }
  return 0;
}
