// continuum-agent: the onboard software of one vehicle.
#include <CLI/CLI.hpp>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stop_token>
#include <thread>

#include "agent_node.hpp"
#include "continuum/dds/grants.hpp"
#include "continuum/handshakes.hpp"
#include "continuum/node/preamble.hpp"

namespace {
std::atomic<bool> g_stop{false};  // the node's stop: a signal, or a renewal
std::atomic<bool> g_signalled{false};
void on_signal(int) {
  g_signalled.store(true);
  g_stop.store(true);
}

double seconds(std::chrono::system_clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}
double seconds(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(t.time_since_epoch()).count();
}

// --matched-file: the discovery benchmark's end point for this agent. Written
// (to a temp name, then renamed, so a reader never sees half a file) once every
// state reader a lockstep step waits for (in-neighbours, other leaders) has
// matched, and with --matched-needs-vehicle the simulator's link too; steady_clock is
// CLOCK_MONOTONIC, common to all processes of one machine, the unix time compares across machines.
void report_matched(std::stop_token stop, const continuum::agent::AgentNode& node, int id,
                    const std::string& path, bool needs_vehicle,
                    std::chrono::steady_clock::time_point started) {
  while (!stop.stop_requested() &&
         !(node.in_neighbours_matched() && (!needs_vehicle || node.vehicle_link_matched())))
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  if (stop.stop_requested()) return;
  const auto mono = std::chrono::steady_clock::now();
  const auto unix_now = std::chrono::system_clock::now();
  const std::string tmp = path + ".tmp";
  if (FILE* f = std::fopen(tmp.c_str(), "w")) {
    std::fprintf(f,
                 "{\"id\": %d, \"in_neighbour_readers\": %zu, \"started_monotonic_s\": %.6f, "
                 "\"matched_monotonic_s\": %.6f, \"matched_unix_s\": %.6f}\n",
                 id, node.in_neighbour_readers(), seconds(started), seconds(mono),
                 seconds(unix_now));
    const bool ok = std::fclose(f) == 0;
    std::error_code ec;
    if (ok) std::filesystem::rename(tmp, path, ec);
    if (ok && !ec) return;
  }
  std::fprintf(stderr, "continuum-agent %d: cannot write %s\n", id, path.c_str());
}

// Secured: while this vehicle waits for its team (in-neighbours, leaders, the
// simulator's link) and a handshake Fast DDS 2.9.1 never completes has stalled
// (docs/security.md), asks for a new participant by stopping the node.
// Returns once the vehicle is served, the mission started, or it asked.
void watch_handshakes(std::stop_token stop, const continuum::dds::Participant& participant,
                      const continuum::agent::AgentNode& node, int id,
                      continuum::ParticipantRenewal& renewal, std::atomic<bool>& renew) {
  const double after_s = renewal.options().after_s;
  while (!stop.stop_requested() && !g_stop.load() && !node.mission_started()) {
    const bool needs_met = node.in_neighbours_matched() && node.vehicle_link_matched();
    const auto stalled = participant.stalled_handshakes(after_s);
    if (renewal.due(needs_met, stalled.size())) {
      std::fprintf(stderr, "continuum-agent %d: not matched yet, and %s\n", id,
                   continuum::renewal_line(stalled, "this agent's", renewal).c_str());
      renew.store(true);
      g_stop.store(true);
      return;
    }
    if (renewal.served()) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
}
// The agent's own options, beside the common ones.
struct Cli {
  int id = 0;
  continuum::node::CommonOptions common;
  continuum::agent::AgentNodeOptions opt;
  std::string matched_file, stats_file;
  bool matched_needs_vehicle = false, no_renewal = false;
};

void add_options(CLI::App& app, Cli& c) {
  app.add_option("--id", c.id, "this vehicle's agent id (from the config)")->required();
  continuum::node::add_common_options(app, c.common);
  app.add_option("--matched-file", c.matched_file,
                 "write a JSON line here once every in-neighbour's state topic is matched "
                 "(bench/discovery)");
  app.add_flag("--matched-needs-vehicle", c.matched_needs_vehicle,
               "write the --matched-file only once the simulator's link to this vehicle is "
               "matched too (continuum-launch)");
  app.add_flag("--no-renewal", c.no_renewal,
               "secured: never renew this agent's participant when a handshake stalls "
               "(security.renew_after); continuum-launch restarts the agents it starts instead");
  app.add_flag_callback(
      "--realtime", [&c] { c.opt.time_mode = continuum::TimeMode::kRealtime; },
      "real time, with a continuum-sim --realtime: wait for no in-neighbour state, and "
      "act on missed DDS deadlines (docs/reliability.md)");
  app.add_option("--stats-file", c.stats_file,
                 "write this agent's statistics (JSON: samples rejected per reason, neighbour "
                 "waits, DDS deadlines missed, mocap gaps, final mode) here at exit");
  app.add_option("--link-cut-at", c.opt.link_cut_at_s,
                 "write no state stamped at this simulated time (s) or later: an injected "
                 "link-cut (continuum-launch --fault link-cut@T:ID)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--exit-after-silence", c.opt.sim_silence_s,
                 "exit when no sensor frame arrived for this long (s); 0: never")
      ->check(CLI::NonNegativeNumber);
}

// The --stats-file document (docs/reliability.md).
nlohmann::json stats_json(int id, const continuum::agent::AgentNode& node) {
  const auto report = node.report();
  const auto& sensors = node.rejected_sensors();
  nlohmann::json j;
  j["id"] = id;
  j["mode"] = continuum::to_string(node.stack().mode());
  j["neighbor_waits_timed_out"] = report.waits_timed_out;
  j["mocap_gaps"] = node.stack().status().mocap_gaps;
  j["stale_neighbor_events"] = node.stack().status().stale_neighbor_events;
  for (std::size_t i = 0; i < continuum::kSampleRejectCount; ++i) {
    const auto r = static_cast<continuum::SampleReject>(i);
    j["rejected"]["neighbor_state"][continuum::to_string(r)] = report.state_rejects.count(r);
    j["rejected"]["sensors"][continuum::to_string(r)] = sensors.count(r);
  }
  j["deadlines_missed"]["sensors"] = report.sensor_deadlines_missed;
  j["deadlines_missed"]["states"] = nlohmann::json::object();
  for (const auto& [from, n] : report.state_deadlines_missed)
    j["deadlines_missed"]["states"][std::to_string(from)] = n;
  j["sim_lost"] = report.sim_lost;
  j["neighbor_link"] = {{"offered", report.link_offered}, {"lost", report.link_lost}};
  j["config_mismatch"] = report.refusal ? nlohmann::json(*report.refusal) : nlohmann::json(nullptr);
  return j;
}

/// px4 interface: PX4 denied arming or offboard mode, left offboard, or
/// stopped sending odometry (docs/px4.md); the launcher names the agent.
constexpr int kExitVehicleLost = 5;

// After the node stopped: the statistics, the rejects, and the exit status.
int finish(const Cli& c, const continuum::agent::AgentNode& node) {
  const int id = c.id;
  const auto report = node.report();
  const auto& states = report.state_rejects;
  const auto& sensors = node.rejected_sensors();
  if (!c.stats_file.empty()) {
    std::ofstream out(c.stats_file);
    out << stats_json(id, node).dump(2) << "\n";
    if (!out)
      std::fprintf(stderr, "continuum-agent %d: cannot write %s\n", id, c.stats_file.c_str());
  }
  if (states.total() + sensors.total() > 0)
    std::fprintf(stderr, "continuum-agent %d: rejected neighbour states: %s; sensor samples: %s\n",
                 id, states.describe().c_str(), sensors.describe().c_str());
  if (report.sim_lost) {
    std::fprintf(stderr,
                 "continuum-agent %d: the simulator was lost (no sensor frame for %.3f s) in mode "
                 "%s at t = %.3f s: failsafe, exiting\n",
                 id, report.sim_silent_s, continuum::to_string(node.stack().mode()),
                 node.stack().status().stamp_s);
    return 3;
  }
  if (report.refusal) {
    std::fprintf(stderr, "continuum-agent %d: %s\n", id, report.refusal->c_str());
    return 2;
  }
  if (node.vehicle_failed()) {
    // The line that says why came when it happened (docs/px4.md).
    std::fprintf(stderr,
                 "continuum-agent %d: its PX4 vehicle is out of offboard control: exiting with "
                 "status %d\n",
                 id, kExitVehicleLost);
    return kExitVehicleLost;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  const auto started = std::chrono::steady_clock::now();
  CLI::App app{
      "continuum-agent: one vehicle's flight stack (estimation, guidance, control) on DDS"};
  Cli c;
  add_options(app, c);
  auto pre = continuum::node::start(
      app, argc, argv, "continuum-agent", c.common,
      [&c](const continuum::TeamConfig&) { return continuum::dds::agent_identity(c.id); },
      [&c](const continuum::TeamConfig& cfg) {
        try {
          (void)cfg.agent(c.id);
          return std::string();
        } catch (const std::out_of_range&) {
          return "--id " + std::to_string(c.id) + ": no agent with that id in " + c.common.config;
        }
      });
  if (!pre.config) return pre.exit_status;
  const continuum::TeamConfig& cfg = *pre.config;
  const std::string& security = c.common.security;
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  continuum::ParticipantRenewal renewal(
      {cfg.security.renew_after_s,
       security.empty() || c.no_renewal ? 0 : cfg.security.max_renewals});
  try {
    // One participant at a time; a renewal starts this vehicle's DDS side afresh.
    for (bool renewing = false;; renewing = true) {
      // Only now: the old node stopped on it and is gone.
      if (renewing) g_stop.store(false);
      continuum::dds::Participant participant(c.common.domain,
                                              "continuum-agent-" + std::to_string(c.id), security);
      continuum::agent::AgentNode node(participant, c.id, cfg, c.opt);
      // Stopped and joined on every way out of this block, before the node goes.
      std::jthread matched;
      if (!c.matched_file.empty())
        matched = std::jthread(report_matched, std::cref(node), c.id, c.matched_file,
                               c.matched_needs_vehicle, started);
      std::atomic<bool> renew{false};
      std::jthread watch;
      if (renewal.enabled() && renewal.renewals() < renewal.options().max_renewals &&
          !renewal.served())
        watch = std::jthread(watch_handshakes, std::cref(participant), std::cref(node), c.id,
                             std::ref(renewal), std::ref(renew));
      node.run(g_stop);
      watch = {};
      if (renew.load() && !g_signalled.load()) continue;
      return finish(c, node);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "continuum-agent %d: %s\n", c.id, e.what());
    return 1;
  }
}
