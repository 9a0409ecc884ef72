// continuum-agent: the onboard software of one vehicle.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "agent_node.hpp"
#include "continuum/config.hpp"

namespace {
std::atomic<bool> g_stop{false};
void on_signal(int) { g_stop.store(true); }
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "continuum-agent: one vehicle's flight stack (estimation, guidance, control) on DDS"};
  int id = 0;
  std::string config;
  std::vector<std::string> overrides;
  int domain = 0;
  continuum::agent::AgentNodeOptions opt;
  bool realtime = false;
  app.add_option("--id", id, "this vehicle's agent id (from the config)")->required();
  app.add_option("--config", config, "team configuration (YAML)")
      ->required()
      ->check(CLI::ExistingFile);
  app.add_option("--set", overrides, "override a config value: key.path=value (repeatable)");
  app.add_option("--domain", domain, "DDS domain id")->check(CLI::Range(0, 232));
  app.add_flag("--realtime", realtime, "do not wait for in-neighbour states (real-time clock)");
  std::string stats_file;
  app.add_option("--stats-file", stats_file,
                 "write this agent's statistics (JSON: samples rejected per reason, neighbour "
                 "waits, mocap gaps, final mode) here at exit");
  app.add_option("--exit-after-silence", opt.sim_silence_s,
                 "exit when no sensor frame arrived for this long (s); 0: never")
      ->check(CLI::NonNegativeNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  opt.lockstep = !realtime;

  continuum::TeamConfig cfg;
  try {
    cfg = continuum::load_team_config(config, overrides);
    (void)cfg.agent(id);
  } catch (const continuum::yaml::ConfigError& e) {
    std::fprintf(stderr, "continuum-agent: %s\n", e.what());
    return 2;
  } catch (const std::out_of_range&) {
    std::fprintf(stderr, "continuum-agent: --id %d: no agent with that id in %s\n", id,
                 config.c_str());
    return 2;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    continuum::dds::Participant participant(domain, "continuum-agent-" + std::to_string(id));
    continuum::agent::AgentNode node(participant, id, cfg, opt);
    node.run(g_stop);
    const auto states = node.rejected_states();
    const auto& sensors = node.rejected_sensors();
    if (!stats_file.empty()) {
      nlohmann::json j;
      j["id"] = id;
      j["mode"] = continuum::to_string(node.stack().mode());
      j["neighbor_waits_timed_out"] = node.neighbor_waits_timed_out();
      j["mocap_gaps"] = node.stack().status().mocap_gaps;
      j["stale_neighbor_events"] = node.stack().status().stale_neighbor_events;
      for (std::size_t i = 0; i < continuum::kSampleRejectCount; ++i) {
        const auto r = static_cast<continuum::SampleReject>(i);
        j["rejected"]["neighbor_state"][continuum::to_string(r)] = states.count(r);
        j["rejected"]["sensors"][continuum::to_string(r)] = sensors.count(r);
      }
      j["sim_lost"] = node.sim_lost();
      j["neighbor_link"] = {{"offered", node.link_offered()}, {"lost", node.link_lost()}};
      j["config_mismatch"] = node.config_mismatch() ? nlohmann::json(*node.config_mismatch())
                                                    : nlohmann::json(nullptr);
      std::ofstream out(stats_file);
      out << j.dump(2) << "\n";
      if (!out)
        std::fprintf(stderr, "continuum-agent %d: cannot write %s\n", id, stats_file.c_str());
    }
    if (states.total() + sensors.total() > 0)
      std::fprintf(stderr,
                   "continuum-agent %d: rejected neighbour states: %s; sensor samples: %s\n", id,
                   states.describe().c_str(), sensors.describe().c_str());
    if (node.sim_lost()) {
      std::fprintf(
          stderr,
          "continuum-agent %d: the simulator was lost (no sensor frame for %.3f s) in mode "
          "%s at t = %.3f s: failsafe, exiting\n",
          id, node.sim_silent_s(), continuum::to_string(node.stack().mode()),
          node.stack().status().stamp_s);
      return 3;
    }
    if (auto m = node.config_mismatch()) {
      std::fprintf(stderr, "continuum-agent %d: %s\n", id, m->c_str());
      return 2;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "continuum-agent %d: %s\n", id, e.what());
    return 1;
  }
  return 0;
}
