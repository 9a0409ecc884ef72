// The DDS-free part of continuum-launch: options, the command lines of the
// team's processes, the default mission timing, and the result. main.cpp adds
// the DDS participant that sends the MissionCommand and runs the loop.
#pragma once

#include <nlohmann/json.hpp>

#include <map>
#include <optional>
#include <string>
#include <vector>

#include "continuum/config.hpp"
#include "continuum/fault_schedule.hpp"
#include "discovery.hpp"
#include "process.hpp"
#include "startup.hpp"

namespace continuum::launch {

/// Exit statuses of continuum-launch (docs/launch.md).
inline constexpr int kExitHeld = 0;           ///< flight ended, every constraint held
inline constexpr int kExitViolated = 1;       ///< flight ended, a constraint was violated
inline constexpr int kExitBadInput = 2;       ///< bad command line or config; nothing started
inline constexpr int kExitFailure = 4;        ///< a process died, timed out, or could not start
inline constexpr int kExitInterrupted = 130;  ///< SIGINT / SIGTERM / SIGHUP

struct Options {
  std::string config;
  TimeMode time_mode = TimeMode::kLockstep;
  bool json = false;
  std::optional<int> domain;
  std::vector<std::string> sets;
  double timeout_s = 600.0;  ///< wall clock, from the first spawn to the monitor's end
  /// Wall clock from the first spawn until every agent has matched and the
  /// monitor is ready; default: default_startup_timeout_s().
  std::optional<double> startup_timeout_s;
  double takeoff_at_s = 0.5;
  std::optional<double> start_at_s;  ///< default: default_start_at_s()
  std::string bin_dir;               ///< empty: the launcher's own directory
  std::string dds_profile;           ///< empty: default_dds_profile()
  std::string log;                   ///< monitor CSV; empty: none (a temp one with --plot)
  std::string plot_dir;
  std::string record;    ///< --record: the monitor's MCAP recording; empty: none
  std::string foxglove;  ///< --foxglove [HOST:]PORT: the monitor's live view; empty: none
  bool no_monitor_live = false;
  /// --monitor-live-rows K: the live monitor's --live-rows (unset: its default).
  std::optional<int> monitor_live_rows;
  /// How long a process may take to stop after SIGTERM / SIGINT before SIGKILL.
  double grace_s = 5.0;
  /// --netns PREFIX: every child runs in network namespace PREFIX-<role> (ip netns
  /// exec) and the launcher itself in PREFIX-launch (docs/deploy.md).
  std::string netns;
  /// --netns-hosts K (with --netns): the agents share K namespaces
  /// PREFIX-host1..PREFIX-hostK, as K hosts would, in config order (0: one each).
  int netns_hosts = 0;
  /// --discovery (--discovery-server is `server`): what the command line asks for.
  DiscoveryRequest discovery = DiscoveryRequest::kAuto;
  /// A Fast DDS discovery server instead of multicast discovery: asked for, or
  /// chosen by choose_discovery() before anything starts (launch_team()).
  bool discovery_server = false;
  /// --emit-compose FILE: write the team's docker-compose file and exit.
  std::string emit_compose;
  /// --mission-only: only send the MissionCommand, once the team has matched (compose).
  bool mission_only = false;
  /// --secure: DDS Security for every process (also security.enabled in the config).
  bool secure = false;
  /// --pki DIR: the team's PKI (continuum-pki); empty: security.pki, else one made for the run.
  std::string pki;
  /// --mission-match-wait S: how long one participant of the launcher waits
  /// for the team's readers of the MissionCommand (MissionWaitOptions::match_wait_s).
  double mission_match_wait_s = kMissionMatchWait_s;
  /// --fault KIND@T[:AGENT] (repeatable): faults injected at simulated times,
  /// acted on when the simulator's clock passes them (docs/reliability.md).
  std::vector<Fault> faults;
};

/// Parses argv with CLI11. Returns nullopt and sets `exit_code` when the program
/// should stop at once: 0 after --help, kExitBadInput on a bad command line
/// (the message is printed to stderr).
std::optional<Options> parse_options(int argc, const char* const* argv, int& exit_code);

/// Checks opt.faults against the team (check_faults): empty, or why not.
std::string check_fault_options(const Options& opt, const TeamConfig& cfg);

/// Margin after the climb for every vehicle to come within control.hold_tolerance
/// of its hold point before the plan starts (the plan starts at rest, so a later
/// start costs only time; one that comes too early eats into waypoint 0's rest).
inline constexpr double kTakeoffSettle_s = 1.0;
/// Sim time of mission start when --start-at is not given.
double default_start_at_s(const TeamConfig& cfg, double takeoff_at_s);
/// Sim time by which the flight must be over: mission start, the plan, the
/// landing, and kFlightSimTimeMargin_s; passed to continuum-sim --max-sim-time.
inline constexpr double kFlightSimTimeMargin_s = 120.0;
double flight_sim_time_limit_s(const Options& opt, const TeamConfig& cfg);

/// How long a team of `agents` may take to start without --startup-timeout:
/// 60 s + 1 s per agent, because spawning and discovery grow with the team
/// (docs/launch.md), twice that secured (a lost authentication message is
/// resent after 0.5 s, then doubling, so matching takes longer under load).
double default_startup_timeout_s(const Options& opt, std::size_t agents);

/// The waits and retry counts of a launched run (secured when opt.secure):
/// StartupWaits' defaults with --startup-timeout (or its default) and
/// --mission-match-wait; secured, security.renew_after_s for a stalled
/// handshake; unsecured, no restarts and no renewals.
StartupWaits startup_waits(const Options& opt, const TeamConfig& cfg);
/// --mission-only's: no match_wait_s (it waits for every reader however
/// long), renewals as every process of a secured team has them
/// (security.renew_after_s, security.max_renewals).
MissionWaitOptions mission_only_wait(const Options& opt, const TeamConfig& cfg);

/// How long a real-time team may take to report landed after land_now:
/// from the highest start at control.land_speed, plus the descent's soft
/// start (0.5 s) and the land detector (control.land_detect_s), and as much
/// again for margin (s, wall clock).
double landing_timeout_s(const TeamConfig& cfg);
/// Every agent of `ids` heard of is landed or idle (one never heard of has
/// nothing to wait for).
bool all_down(const std::map<int, FlightMode>& modes, const std::vector<int>& ids);

/// A path the run will write and the option that names it.
struct OutputPath {
  std::string option;  ///< "--log", "--plot", "--emit-compose"
  std::string path;
  bool is_dir = false;  ///< the path is a directory to write into (--plot)
};
/// What the run writes on the user's behalf: --log CSV, --plot DIR,
/// --emit-compose FILE (and FILE.pki next to it); nothing with --mission-only.
std::vector<OutputPath> output_paths(const Options& opt);
/// Makes the directory of every output path (for --plot, the directory
/// itself), before anything starts. Empty, or why one cannot be written
/// ("--log out/x/flight.csv: cannot create directory out/x: Not a directory").
std::string prepare_output_paths(const Options& opt);

/// $CONTINUUM_CONFIG_DIR, else the source tree's config/ (a compile definition).
std::string default_config_dir();
std::string default_dds_profile();
/// $CONTINUUM_DOMAIN_LOCK_DIR (for tests that must not touch the real locks),
/// else DomainLock::kDefaultDir.
std::string domain_lock_dir();
/// Directory of the running executable (/proc/self/exe).
std::string self_dir();
/// `name` in dir if executable there, else the first match on $PATH; empty if none.
std::string find_executable(const std::string& name, const std::string& dir);

/// Where the team's processes run and how they discover each other.
struct Deployment {
  std::string ip_exe;             ///< ip(8), to wrap each child with --netns
  std::string discovery_exe;      ///< fast-discovery-server, with --discovery-server
  std::string discovery_address;  ///< where it listens (IPv4)
  int discovery_port = 0;
  /// The server's own profile (config/dds_discovery_server.xml), given with
  /// -x; empty: the server's built-in defaults.
  std::string discovery_profile;
  /// Secured: the PKI directory; each process gets --security PKI/<identity>.
  std::string pki;
};

/// The DDS Security identity of a spawned process by its name ("sim",
/// "agent 3", "monitor"; empty for one without, the discovery server).
std::string identity_of(const std::string& process_name);

/// The role names of the network namespaces (PREFIX-<role>): sim, agent<ID>
/// (with --netns-hosts, host1..hostK), monitor, discovery (with the discovery
/// server) and launch (this program).
std::vector<std::string> netns_roles(const Options& opt, const TeamConfig& cfg);
/// The namespace role of the agent `id`, the `index`-th of `agents` in config
/// order: agent<ID>, or with `hosts` > 0 host<1 + index * K / agents>, K =
/// min(hosts, agents): contiguous groups of nearly equal size.
std::string agent_netns_role(int id, std::size_t index, std::size_t agents, int hosts);
std::string netns_name(const std::string& prefix, const std::string& role);
/// /run/netns/NAME, where `ip netns add` binds a namespace.
std::string netns_path(const std::string& name);

/// Fast DDS's discovery-server executable: what `fastdds discovery` runs, started
/// directly so signals reach it (the `fastdds` front end is a Python wrapper
/// that does not pass SIGTERM on). Empty if not installed.
std::string find_discovery_server();
/// "ADDR:PORT" for ROS_DISCOVERY_SERVER (server id 0 is the first entry).
std::string discovery_env(const Deployment& dep);

/// A free UDP port and an address to listen on for the discovery server: inside
/// the network namespace at `ns_path` (its first non-loopback IPv4 address) or,
/// with an empty path, 127.0.0.1 here. False with the reason in *error.
bool probe_discovery_endpoint(const std::string& ns_path, std::string& address, int& port,
                              std::string* error);

/// Moves this process into the network namespace at `path` (setns; needs
/// CAP_SYS_ADMIN, i.e. root). Call before any thread exists. Empty or the reason.
std::string enter_netns(const std::string& path);

/// The docker-compose file (version 2.4) for the team: one service per agent,
/// the simulator, the monitor (whose exit status is the run's with `up
/// --exit-code-from monitor`), a mission service that sends the MissionCommand
/// once the monitor is ready, and with --discovery-server a discovery service;
/// a bridge network, UDP only (dds_multihost.xml), a healthcheck per service.
/// A config in config/ is referred to inside the image, any other is bind-mounted.
std::string compose_yaml(const Options& opt, const TeamConfig& cfg);

/// Files a run uses in its private temp dir (log may be the user's).
struct RunFiles {
  std::string sim_stats;
  std::string monitor_json;
  std::string log;            ///< empty: no --log for the monitor
  std::string monitor_ready;  ///< the monitor creates it once it has matched the team
  /// Where each agent writes its --matched-file (matched_file()); empty: none.
  std::string matched_dir;
};
/// Agent `id`'s --matched-file in files.matched_dir: it exists once the agent's
/// readers of the teammates' states it waits for (in-neighbours, other leaders)
/// have all matched (AgentNode::in_neighbours_matched).
std::string matched_file(const RunFiles& files, int id);

/// Command lines of the team, in spawn order: sim, agents (config order),
/// monitor. Every one gets --config, the --sets and --domain, and the DDS
/// profile in its environment; each agent its --matched-file. The simulator
/// gets --launcher-evidence and every --fault; an agent with a link-cut
/// fault its --link-cut-at. `monitor_live` hands the monitor the
/// terminal. With dep.discovery_exe the discovery server comes first (name "discovery") and every
/// team process gets ROS_DISCOVERY_SERVER; with opt.netns every command is wrapped in `ip netns
/// exec PREFIX-<role>`.
std::vector<SpawnOptions> team_commands(const Options& opt, const TeamConfig& cfg,
                                        const std::string& bin_dir, int domain,
                                        const std::string& dds_profile, const RunFiles& files,
                                        bool monitor_live, const Deployment& dep = {});

/// The launcher's status from the monitor's: 0 and 1 as they are, 2 (bad input)
/// as 2, anything else (3 = incomplete, a signal, ...) kExitFailure.
int exit_code_from_monitor(const ExitStatus& s);

/// How a run ended: the "outcome" of --json.
enum class Outcome {
  kFlightEnded,     ///< the monitor exited: the flight is over
  kAgentFailed,     ///< the flight ended, but an agent died during it
  kChildFailed,     ///< the simulator, the monitor or a helper ended first
  kTimeout,         ///< --timeout passed (wall clock)
  kInterrupted,     ///< a signal stopped the run
  kSpawnFailed,     ///< the team could not be started or sent its mission
  kStartupTimeout,  ///< the team did not match within --startup-timeout (wall clock)
};
/// flight_ended, agent_failed, child_failed, timeout, interrupted, spawn_failed,
/// startup_timeout.
const char* to_string(Outcome o);

/// What the launcher's exit status depends on, once the team is down.
struct RunEnd {
  Outcome outcome = Outcome::kSpawnFailed;
  bool interrupted = false;         ///< a signal stopped the team (also during the plot)
  int monitor_code = kExitFailure;  ///< exit_code_from_monitor() of a flight that ended
  bool others_clean = true;         ///< sim, surviving agents and discovery exited 0
  bool agent_died = false;          ///< an agent died during the flight
  bool plot_failed = false;         ///< --plot was asked for and failed
};
/// The exit status policy: kExitInterrupted when interrupted; for a flight
/// that ended, the monitor's verdict if every other process exited cleanly,
/// else kExitFailure; a dead agent makes any status but kExitBadInput
/// kExitFailure, and so does a failed plot of a held flight; every other
/// outcome is kExitFailure.
int exit_status(const RunEnd& e);

/// The lost-vehicle clearance rule (lost_clearance.hpp) applied to the
/// simulator's losses (its stats' lost_agents: id -> simulated time), in the
/// order they fell, the plan starting at mission_start_s: one object per loss
/// (agent, lost_at_s, clear, clearance_m, required_m, closest_agent,
/// closest_at_s, hold_clearance_m); an empty array without losses or stats.
/// What the rule says of the run; the team does not act on it yet.
nlohmann::json lost_clearance_json(const TeamConfig& cfg, const nlohmann::json& sim,
                                   double mission_start_s);

/// The whole JSON object in `path`, or null (with the reason in *error).
nlohmann::json read_json_file(const std::string& path, std::string* error);

/// What --json prints: sim_time_s, wall_time_s, real_time_factor (from the
/// sim), domain, agents (the monitor's), monitor, sim, processes, and the
/// launcher's own outcome, exit_status, mission timing and startup times.
struct RunResult {
  int domain = 0;
  std::string outcome;  ///< to_string(Outcome)
  int exit_status = 0;
  double takeoff_time_s = 0.0;
  double mission_start_time_s = 0.0;
  std::uint64_t config_fingerprint = 0;
  nlohmann::json sim;        ///< null when the sim wrote no stats
  nlohmann::json monitor;    ///< null when the monitor wrote no summary
  nlohmann::json startup;    ///< StartupProgress::json(); null if the team was never waited for
  nlohmann::json discovery;  ///< DiscoveryChoice::json(); null when not set
  nlohmann::json lost_clearance = nlohmann::json::array();     ///< lost_clearance_json()
  std::vector<std::pair<std::string, std::string>> processes;  ///< name -> how it ended
  std::vector<std::pair<std::string, Usage>> usage;            ///< name -> what it used
};
/// Per process kind ("agent", "sim", "monitor", "discovery": a name's first
/// word): count, CPU seconds (total, and of the busiest process), peak RSS
/// (largest and median, kB) and context switches (voluntary and involuntary, summed
/// over the kind's processes and all their threads).
nlohmann::json usage_json(const std::vector<std::pair<std::string, Usage>>& usage);
nlohmann::json result_json(const RunResult& r);

/// The launcher's last line on how the processes ended, short at any team size: the
/// agents that ended as most of them did are counted ("100 agents exited with status 0"),
/// every other agent is named with how it ended, and every other process is named, in
/// order. A lone agent is named, never counted.
std::string summarise_ends(const std::vector<std::pair<std::string, std::string>>& processes);

}  // namespace continuum::launch
