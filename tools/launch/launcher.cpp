#include "launcher.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <ifaddrs.h>
#include <net/if.h>
#include <netinet/in.h>
#include <sched.h>
#include <sys/socket.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "continuum/dds/grants.hpp"
#include "continuum/lost_clearance.hpp"
#include "continuum/team.hpp"

namespace continuum::launch {

namespace fs = std::filesystem;

std::optional<Options> parse_options(int argc, const char* const* argv, int& exit_code) {
  Options o;
  CLI::App app(
      "continuum-launch: runs a Continuum team on one machine - the simulator, one agent per "
      "vehicle of CONFIG and the monitor - sends the MissionCommand and exits with the monitor's "
      "verdict (0 every constraint held, 1 one was violated, 2 bad input, 4 a process died or the "
      "run timed out, 130 interrupted). See docs/launch.md.",
      "continuum-launch");
  app.add_option("CONFIG", o.config, "team configuration (YAML, docs/config.md)")->required();
  app.add_flag_callback(
      "--realtime", [&o] { o.time_mode = TimeMode::kRealtime; },
      "run the simulator in real time (passed to continuum-sim)");
  app.add_flag(
      "--json", o.json,
      "print one JSON object with the results on stdout; children's output goes to stderr");
  app.add_option("--domain", o.domain,
                 "DDS domain id (default: a free one in [1, 232], locked for the run)")
      ->check(CLI::Range(0, 232));
  // One value per --set, so "--set a=1 CONFIG" does not swallow CONFIG.
  app.add_option("--set", o.sets, "override a config value, key.path=value (repeatable)")
      ->allow_extra_args(false);
  app.add_option("--timeout", o.timeout_s, "wall-clock limit of the flight in s (default 600)")
      ->check(CLI::PositiveNumber);
  app.add_option(
         "--startup-timeout", o.startup_timeout_s,
         "wall-clock limit in s for every agent to match and the monitor to be ready "
         "(default 60 + 1 per agent, twice that with --secure); progress is reported on stderr "
         "meanwhile")
      ->check(CLI::PositiveNumber);
  app.add_option("--takeoff-at", o.takeoff_at_s, "sim time of take-off in s (default 0.5)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--start-at", o.start_at_s,
                 "sim time of mission start in s (default: take-off + climb time + 1 s settle)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--bin-dir", o.bin_dir,
                 "where continuum-sim, -agent, -monitor, -plot are (default: this program's "
                 "directory)");
  app.add_option("--dds-profile", o.dds_profile,
                 "Fast DDS XML profile for every process (default: config/dds_localhost.xml)");
  app.add_option("--log", o.log, "CSV log of every sample (passed to continuum-monitor)");
  app.add_option("--plot", o.plot_dir, "after the flight, draw the figures into this directory");
  app.add_option("--record", o.record,
                 "record the flight as an MCAP file for Foxglove (passed to continuum-monitor; "
                 "docs/foxglove.md)");
  app.add_option("--foxglove", o.foxglove,
                 "serve the flight live to Foxglove or Lichtblick on [HOST:]PORT (HOST default "
                 "127.0.0.1), Foxglove WebSocket protocol (passed to continuum-monitor; "
                 "docs/foxglove.md)");
  app.add_flag("--no-monitor-live", o.no_monitor_live,
               "no live status table, even on a terminal (the monitor's output is prefixed)");
  app.add_option("--monitor-live-rows", o.monitor_live_rows,
                 "the live view's height in lines (passed to continuum-monitor as --live-rows; "
                 "default: the terminal's height less one)")
      ->check(CLI::Range(1, 100000));
  app.add_option("--grace", o.grace_s,
                 "s a process may take to stop after SIGTERM/SIGINT before SIGKILL (default 5)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--netns", o.netns,
                 "run each process in its own network namespace PREFIX-sim, PREFIX-agent<ID>, "
                 "PREFIX-monitor (PREFIX-discovery) via `ip netns exec`, and this launcher in "
                 "PREFIX-launch; they must exist (root only; docs/deploy.md)");
  std::string discovery = "auto";
  app.add_option("--discovery", discovery,
                 "how the processes discover each other: server (a Fast DDS discovery server, "
                 "fast-discovery-server, on a free port), multicast, or auto: the server for more "
                 "than " +
                     std::to_string(kServerDiscoveryAbove) +
                     " agents unless secured (default auto; docs/deploy.md)")
      ->check(CLI::IsMember({"auto", "multicast", "server"}));
  bool discovery_server_flag = false;
  app.add_flag("--discovery-server", discovery_server_flag, "the same as --discovery server");
  app.add_option("--netns-hosts", o.netns_hosts,
                 "with --netns: the agents share K namespaces PREFIX-host1..PREFIX-hostK (as K "
                 "hosts would, in config order) instead of one each")
      ->check(CLI::Range(1, 100000));
  app.add_option("--emit-compose", o.emit_compose,
                 "write a docker-compose file for this team to FILE and exit (docs/deploy.md)");
  app.add_flag("--secure", o.secure,
               "DDS Security for every process: authenticated, access-controlled, encrypted "
               "(docs/security.md); also security.enabled in the config");
  app.add_option("--pki", o.pki,
                 "with --secure: the team's PKI directory (continuum-pki); default: "
                 "security.pki of the config, else one created for the run");
  app.add_option("--mission-match-wait", o.mission_match_wait_s,
                 "s the launcher's participant waits for the team's readers of the MissionCommand "
                 "before it writes anyway or, secured, is renewed (default 10)")
      ->check(CLI::NonNegativeNumber);
  std::vector<std::string> fault_specs;
  app.add_option("--fault", fault_specs,
                 "inject a fault KIND@T[:AGENT] when the simulator's clock passes T (s): kill, "
                 "stop (SIGSTOP), mocap-loss, link-cut (its states dropped), sim-kill (no AGENT); "
                 "repeatable. In lockstep it lands at the same tick in every run "
                 "(docs/reliability.md)")
      ->allow_extra_args(false);
  app.add_flag("--mission-only", o.mission_only,
               "start nothing: send the MissionCommand once the team's readers matched and stay "
               "until SIGINT/SIGTERM (the compose file's mission service)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    exit_code = rc == 0 ? 0 : kExitBadInput;
    return std::nullopt;
  }
  if (o.start_at_s && *o.start_at_s < o.takeoff_at_s) {
    std::cerr << "continuum-launch: --start-at " << *o.start_at_s << " s is before --takeoff-at "
              << o.takeoff_at_s << " s\n";
    exit_code = kExitBadInput;
    return std::nullopt;
  }
  if (!o.netns.empty() &&
      (o.netns.find('/') != std::string::npos || o.netns.front() == '.' || o.netns.size() > 200)) {
    std::cerr << "continuum-launch: --netns " << o.netns
              << ": expected a namespace name prefix (no '/', not starting with '.')\n";
    exit_code = kExitBadInput;
    return std::nullopt;
  }
  o.discovery = parse_discovery_request(discovery).value_or(DiscoveryRequest::kAuto);
  if (discovery_server_flag) {
    if (o.discovery == DiscoveryRequest::kMulticast) {
      std::cerr << "continuum-launch: --discovery-server and --discovery multicast contradict "
                   "each other\n";
      exit_code = kExitBadInput;
      return std::nullopt;
    }
    o.discovery = DiscoveryRequest::kServer;
  }
  o.discovery_server = o.discovery == DiscoveryRequest::kServer;
  if (o.netns_hosts > 0 && o.netns.empty()) {
    std::cerr << "continuum-launch: --netns-hosts needs --netns\n";
    exit_code = kExitBadInput;
    return std::nullopt;
  }
  if (o.mission_only && (!o.emit_compose.empty() || !o.netns.empty() || o.discovery_server)) {
    std::cerr << "continuum-launch: --mission-only starts nothing; it takes no --emit-compose, "
                 "--netns or --discovery-server\n";
    exit_code = kExitBadInput;
    return std::nullopt;
  }
  if (o.secure && o.discovery_server) {
    // Fast DDS gained a secure discovery server in 2.10 (eProsima/Fast-DDS#3283);
    // 2.9.1's server cannot authenticate, so secured clients never discover through it.
    std::cerr << "continuum-launch: --secure and --discovery-server do not go together with Fast "
                 "DDS 2.9 (no secure discovery server before 2.10; docs/security.md)\n";
    exit_code = kExitBadInput;
    return std::nullopt;
  }
  if (!o.emit_compose.empty() && !o.netns.empty()) {
    std::cerr << "continuum-launch: --emit-compose and --netns do not go together (compose gives "
                 "every service its own network namespace)\n";
    exit_code = kExitBadInput;
    return std::nullopt;
  }
  try {
    for (const auto& f : fault_specs) o.faults.push_back(parse_fault(f));
  } catch (const FaultSpecError& e) {
    std::cerr << "continuum-launch: " << e.what() << "\n";
    exit_code = kExitBadInput;
    return std::nullopt;
  }
  if (!o.faults.empty() && (o.mission_only || !o.emit_compose.empty())) {
    std::cerr << "continuum-launch: --fault needs the launcher to run the team; it takes no "
                 "--mission-only or --emit-compose\n";
    exit_code = kExitBadInput;
    return std::nullopt;
  }
  for (const auto& s : o.sets) {
    if (s.find('=') == std::string::npos) {
      std::cerr << "continuum-launch: --set " << s << ": expected key.path=value\n";
      exit_code = kExitBadInput;
      return std::nullopt;
    }
  }
  return o;
}

std::string check_fault_options(const Options& opt, const TeamConfig& cfg) {
  std::vector<int> ids;
  for (const auto& a : cfg.agents) ids.push_back(a.id);
  return check_faults(opt.faults, ids);
}

double default_start_at_s(const TeamConfig& cfg, double takeoff_at_s) {
  return takeoff_at_s + takeoff_climb_s(cfg) + kTakeoffSettle_s;
}

double default_startup_timeout_s(const Options& opt, std::size_t agents) {
  const double s = 60.0 + 1.0 * static_cast<double>(agents);
  return opt.secure ? 2.0 * s : s;
}

double flight_sim_time_limit_s(const Options& opt, const TeamConfig& cfg) {
  double plan_s = 0.0;
  for (std::size_t i = 0; i < cfg.plan.waypoints.size(); ++i) {
    const PlanWaypoint& w = cfg.plan.waypoints[i];
    if (i > 0) plan_s += cfg.plan.segment_time_s(i);
    plan_s += w.hold_s;
  }
  const double land_s =
      cfg.control.land_delay_s + max_start_height_m(cfg) / cfg.control.land_speed_m_s;
  return opt.start_at_s.value_or(default_start_at_s(cfg, opt.takeoff_at_s)) + plan_s + land_s +
         kFlightSimTimeMargin_s;
}

StartupWaits startup_waits(const Options& opt, const TeamConfig& cfg) {
  StartupWaits w;
  w.startup_timeout_s =
      opt.startup_timeout_s.value_or(default_startup_timeout_s(opt, cfg.agents.size()));
  w.mission.match_wait_s = opt.mission_match_wait_s;
  if (opt.secure) {
    w.mission.stall_s = cfg.security.renew_after_s;
  } else {
    // Nothing to authenticate: a reader that is late is only slow.
    w.restarts.max_restarts = 0;
    w.mission.max_renewals = 0;
  }
  return w;
}

MissionWaitOptions mission_only_wait(const Options& opt, const TeamConfig& cfg) {
  return {std::nullopt, cfg.security.renew_after_s,
          opt.pki.empty() ? 0 : cfg.security.max_renewals};
}

double landing_timeout_s(const TeamConfig& cfg) {
  return 2.0 *
         (max_start_height_m(cfg) / cfg.control.land_speed_m_s + 0.5 + cfg.control.land_detect_s);
}

bool all_down(const std::map<int, FlightMode>& modes, const std::vector<int>& ids) {
  for (int id : ids) {
    auto it = modes.find(id);
    if (it == modes.end()) continue;
    if (it->second != FlightMode::kLanded && it->second != FlightMode::kIdle) return false;
  }
  return true;
}

std::vector<OutputPath> output_paths(const Options& opt) {
  std::vector<OutputPath> out;
  if (opt.mission_only) return out;
  if (!opt.emit_compose.empty()) {
    // Nothing flies: the compose file and its PKI are all it writes.
    out.push_back({"--emit-compose", opt.emit_compose, false});
    return out;
  }
  if (!opt.log.empty()) out.push_back({"--log", opt.log, false});
  if (!opt.record.empty()) out.push_back({"--record", opt.record, false});
  if (!opt.plot_dir.empty()) out.push_back({"--plot", opt.plot_dir, true});
  return out;
}

std::string prepare_output_paths(const Options& opt) {
  for (const auto& o : output_paths(opt)) {
    const fs::path p(o.path);
    const fs::path dir = o.is_dir ? p : p.parent_path();
    if (dir.empty()) continue;  // the working directory
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir, ec))
      return o.option + " " + o.path + ": cannot create directory " + dir.string() + ": " +
             (ec ? ec.message() : std::string("not a directory"));
    if (::access(dir.c_str(), W_OK) != 0)
      return o.option + " " + o.path + ": cannot write in directory " + dir.string() + ": " +
             std::strerror(errno);
  }
  return {};
}

std::string default_config_dir() {
  if (const char* d = std::getenv("CONTINUUM_CONFIG_DIR"); d && *d) return d;
  return CONTINUUM_DEFAULT_CONFIG_DIR;
}

std::string default_dds_profile() { return default_config_dir() + "/dds_localhost.xml"; }

std::string domain_lock_dir() {
  if (const char* d = std::getenv("CONTINUUM_DOMAIN_LOCK_DIR"); d && *d) return d;
  return DomainLock::kDefaultDir;
}

std::string self_dir() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string(".") : exe.parent_path().string();
}

std::string find_executable(const std::string& name, const std::string& dir) {
  auto ok = [](const fs::path& p) {
    std::error_code ec;
    return fs::is_regular_file(p, ec) && ::access(p.c_str(), X_OK) == 0;
  };
  if (!dir.empty() && ok(fs::path(dir) / name)) return (fs::path(dir) / name).string();
  const char* path = std::getenv("PATH");
  if (!path) return {};
  std::stringstream ss(path);
  for (std::string d; std::getline(ss, d, ':');)
    if (!d.empty() && ok(fs::path(d) / name)) return (fs::path(d) / name).string();
  return {};
}

std::string agent_netns_role(int id, std::size_t index, std::size_t agents, int hosts) {
  if (hosts <= 0 || agents == 0) return "agent" + std::to_string(id);
  const std::size_t k = std::min(static_cast<std::size_t>(hosts), agents);
  return "host" + std::to_string(index * k / agents + 1);
}

std::vector<std::string> netns_roles(const Options& opt, const TeamConfig& cfg) {
  std::vector<std::string> r{"launch", "sim", "monitor"};
  for (std::size_t i = 0; i < cfg.agents.size(); ++i) {
    const std::string role =
        agent_netns_role(cfg.agents[i].id, i, cfg.agents.size(), opt.netns_hosts);
    if (std::find(r.begin(), r.end(), role) == r.end()) r.push_back(role);
  }
  if (opt.discovery_server) r.push_back("discovery");
  return r;
}

std::string netns_name(const std::string& prefix, const std::string& role) {
  return prefix + "-" + role;
}

std::string netns_path(const std::string& name) { return "/run/netns/" + name; }

std::string find_discovery_server() { return find_executable("fast-discovery-server", ""); }

std::string discovery_env(const Deployment& dep) {
  return dep.discovery_address + ":" + std::to_string(dep.discovery_port);
}

std::string enter_netns(const std::string& path) {
  Fd fd(::open(path.c_str(), O_RDONLY | O_CLOEXEC));
  if (!fd.valid()) return path + ": " + std::strerror(errno);
  if (::setns(fd.get(), CLONE_NEWNET) != 0)
    return std::string("cannot enter network namespace ") + path + ": " + std::strerror(errno) +
           (errno == EPERM ? " (needs root)" : "");
  return {};
}

bool probe_discovery_endpoint(const std::string& ns_path, std::string& address, int& port,
                              std::string* error) {
  std::string err;
  // A thread of its own: a network namespace is per thread, so only this
  // short-lived one moves into the server's namespace.
  std::thread([&] {
    if (!ns_path.empty()) {
      err = enter_netns(ns_path);
      if (!err.empty()) return;
      ifaddrs* ifs = nullptr;
      if (::getifaddrs(&ifs) != 0) {
        err = std::string("getifaddrs: ") + std::strerror(errno);
        return;
      }
      for (ifaddrs* i = ifs; i; i = i->ifa_next) {
        if (!i->ifa_addr || i->ifa_addr->sa_family != AF_INET) continue;
        if ((i->ifa_flags & IFF_LOOPBACK) || !(i->ifa_flags & IFF_UP)) continue;
        char buf[INET_ADDRSTRLEN];
        const auto* sin = reinterpret_cast<const sockaddr_in*>(i->ifa_addr);
        address = ::inet_ntop(AF_INET, &sin->sin_addr, buf, sizeof buf);
        break;
      }
      ::freeifaddrs(ifs);
      if (address.empty()) {
        err = ns_path + " has no IPv4 address on an interface that is up";
        return;
      }
    } else {
      address = "127.0.0.1";
    }
    // Port 0: the kernel picks a free one. The server binds it a moment later;
    // nothing else in a team takes ports outside the RTPS formula.
    Fd s(::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0));
    sockaddr_in a{};
    a.sin_family = AF_INET;
    ::inet_pton(AF_INET, address.c_str(), &a.sin_addr);
    socklen_t len = sizeof a;
    if (!s.valid() || ::bind(s.get(), reinterpret_cast<sockaddr*>(&a), sizeof a) != 0 ||
        ::getsockname(s.get(), reinterpret_cast<sockaddr*>(&a), &len) != 0) {
      err = "no free UDP port on " + address + ": " + std::strerror(errno);
      return;
    }
    port = ntohs(a.sin_port);
  }).join();
  if (error) *error = err;
  return err.empty();
}

std::string identity_of(const std::string& process_name) {
  if (process_name == "sim") return dds::kSimIdentity;
  if (process_name == "monitor") return dds::kMonitorIdentity;
  if (process_name.rfind("agent ", 0) == 0)
    return dds::agent_identity(std::stoi(process_name.substr(6)));
  return {};
}

namespace {

// Every digit, so that the child reads back the very time given.
std::string exact(double v) {
  std::ostringstream os;
  os.precision(17);
  os << v;
  return os.str();
}

}  // namespace

std::string matched_file(const RunFiles& files, int id) {
  return (fs::path(files.matched_dir) / ("agent" + std::to_string(id) + ".matched")).string();
}

std::vector<SpawnOptions> team_commands(const Options& opt, const TeamConfig& cfg,
                                        const std::string& bin_dir, int domain,
                                        const std::string& dds_profile, const RunFiles& files,
                                        bool monitor_live, const Deployment& dep) {
  std::vector<std::string> env = {"FASTRTPS_DEFAULT_PROFILES_FILE=" + dds_profile};
  // Fast DDS 2.9 makes a participant with the default (SIMPLE) discovery a
  // client of the servers listed here; the profile can stay the same.
  if (!dep.discovery_exe.empty()) env.push_back("ROS_DISCOVERY_SERVER=" + discovery_env(dep));
  auto common = [&](std::vector<std::string> argv) {
    argv.insert(argv.end(), {"--config", opt.config, "--domain", std::to_string(domain)});
    for (const auto& s : opt.sets) argv.insert(argv.end(), {"--set", s});
    return argv;
  };
  const fs::path bin(bin_dir);
  std::vector<SpawnOptions> out;

  if (!dep.discovery_exe.empty()) {
    std::vector<std::string> argv{dep.discovery_exe,
                                  "-i",
                                  "0",
                                  "-l",
                                  dep.discovery_address,
                                  "-p",
                                  std::to_string(dep.discovery_port)};
    if (!dep.discovery_profile.empty()) argv.insert(argv.end(), {"-x", dep.discovery_profile});
    out.push_back({"discovery", argv, {"FASTRTPS_DEFAULT_PROFILES_FILE=" + dds_profile}});
  }

  SpawnOptions sim{"sim", common({(bin / "continuum-sim").string()}), env};
  // The monitor must see the flight's ground truth from its first tick.
  sim.argv.insert(sim.argv.end(), {"--stats-file", files.sim_stats, "--truth-readers", "1"});
  // A flight that cannot end (a vehicle that never finishes its take-off, say)
  // must not tick on silently until the wall-clock timeout.
  sim.argv.insert(sim.argv.end(),
                  {"--max-sim-time", std::to_string(flight_sim_time_limit_s(opt, cfg))});
  if (opt.time_mode == TimeMode::kRealtime) sim.argv.push_back("--realtime");
  // The launcher reports every end of a process it started (waitpid), so in
  // lockstep the simulator needs no wall-clock lease to know one is gone.
  sim.argv.push_back("--launcher-evidence");
  for (const Fault& f : opt.faults) sim.argv.insert(sim.argv.end(), {"--fault", to_spec(f)});
  out.push_back(std::move(sim));

  for (const auto& a : cfg.agents) {
    SpawnOptions agent{"agent " + std::to_string(a.id),
                       common({(bin / "continuum-agent").string(), "--id", std::to_string(a.id)}),
                       env};
    // In real time no agent may wait for its in-neighbours (a stalled one
    // would stall it too): each flies on what it has and the link's DEADLINE
    // says when that is too old.
    if (opt.time_mode == TimeMode::kRealtime) agent.argv.push_back("--realtime");
    for (const Fault& f : opt.faults)
      if (f.kind == FaultKind::kLinkCut && f.agent == a.id)
        agent.argv.insert(agent.argv.end(), {"--link-cut-at", exact(f.at_s)});
    // Matched with the simulator too: a vehicle the simulator cannot reach would
    // hold a lockstep team at its first tick (and a secured pair that never
    // authenticates is found here, docs/security.md).
    if (!files.matched_dir.empty())
      agent.argv.insert(agent.argv.end(), {"--matched-file", matched_file(files, a.id),
                                           "--matched-needs-vehicle", "--no-renewal"});
    out.push_back(std::move(agent));
  }

  SpawnOptions mon{"monitor", common({(bin / "continuum-monitor").string()}), env};
  mon.argv.insert(mon.argv.end(), {"--json-file", files.monitor_json});
  if (!files.monitor_ready.empty())
    mon.argv.insert(mon.argv.end(), {"--ready-file", files.monitor_ready});
  if (!files.log.empty()) mon.argv.insert(mon.argv.end(), {"--log", files.log});
  if (!opt.record.empty()) mon.argv.insert(mon.argv.end(), {"--record", opt.record});
  if (!opt.foxglove.empty()) mon.argv.insert(mon.argv.end(), {"--foxglove", opt.foxglove});
  mon.argv.push_back(monitor_live ? "--live" : "--no-live");
  if (monitor_live && opt.monitor_live_rows)
    mon.argv.insert(mon.argv.end(), {"--live-rows", std::to_string(*opt.monitor_live_rows)});
  if (monitor_live) mon.output = OutputMode::kInherit;
  out.push_back(std::move(mon));

  if (!dep.pki.empty())
    for (auto& c : out)
      if (const std::string id = identity_of(c.name); !id.empty())
        c.argv.insert(c.argv.end(), {"--security", (fs::path(dep.pki) / id).string()});

  if (!opt.netns.empty()) {
    std::size_t agent_index = 0;
    for (auto& c : out) {
      std::string role = c.name;
      role.erase(std::remove(role.begin(), role.end(), ' '), role.end());  // "agent 3" -> agent3
      if (c.name.rfind("agent ", 0) == 0 && agent_index < cfg.agents.size()) {
        role = agent_netns_role(cfg.agents[agent_index].id, agent_index, cfg.agents.size(),
                                opt.netns_hosts);
        ++agent_index;
      }
      // ip execs the program (no fork), so the pid, the signals and PDEATHSIG
      // are the program's own.
      std::vector<std::string> wrapped{dep.ip_exe, "netns", "exec", netns_name(opt.netns, role)};
      wrapped.insert(wrapped.end(), c.argv.begin(), c.argv.end());
      c.argv = std::move(wrapped);
    }
  }
  return out;
}

namespace {

std::string quoted(const std::string& s) { return nlohmann::json(s).dump(); }

std::string flow_list(const std::vector<std::string>& v) {
  std::string out = "[";
  for (std::size_t i = 0; i < v.size(); ++i) out += (i ? ", " : "") + quoted(v[i]);
  return out + "]";
}

}  // namespace

std::string compose_yaml(const Options& opt, const TeamConfig& cfg) {
  // Paths inside the image (docker/Dockerfile).
  const std::string image_config_dir = "/opt/continuum/config";
  const std::string profile = image_config_dir + "/dds_multihost.xml";
  // A config shipped in config/ is in the image; any other is mounted read-only.
  std::error_code ec;
  const fs::path cfg_abs = fs::weakly_canonical(fs::absolute(opt.config), ec);
  const fs::path shipped = fs::weakly_canonical(default_config_dir(), ec);
  const bool in_image = cfg_abs.parent_path() == shipped;
  const std::string cfg_in = in_image ? image_config_dir + "/" + cfg_abs.filename().string()
                                      : "/opt/continuum/team/" + cfg_abs.filename().string();
  // The header names the config the way the file came about, independent of the cwd.
  const std::string config_arg =
      in_image ? "config/" + cfg_abs.filename().string() : cfg_abs.string();
  const std::string domain = std::to_string(opt.domain.value_or(0));
  // A fixed address for the discovery server: clients find it by address
  // (ROS_DISCOVERY_SERVER), so the subnet is pinned when there is one.
  const std::string subnet = "172.31.231.0/24", server_ip = "172.31.231.2";

  auto args = [&](std::vector<std::string> argv) {
    argv.insert(argv.end(), {"--config", cfg_in, "--domain", domain, "--dds-profile", profile});
    for (const auto& s : opt.sets) argv.insert(argv.end(), {"--set", s});
    return argv;
  };
  // Secured: each service mounts its own identity only (never the CA keys).
  const std::string image_pki = "/opt/continuum/pki";
  auto identity = [&](const std::string& service) -> std::string {
    if (!opt.secure || service == "discovery") return {};
    return service == "mission" ? std::string(dds::kOperatorIdentity) : service;
  };
  auto secured = [&](std::vector<std::string> argv, const std::string& service) {
    if (const std::string id = identity(service); !id.empty() && service != "mission")
      argv.insert(argv.end(), {"--security", image_pki + "/" + id});
    return argv;
  };
  std::ostringstream y;
  auto service = [&](const std::string& name, const std::vector<std::string>& command,
                     const std::vector<std::string>& health,
                     const std::vector<std::pair<std::string, std::string>>& depends,
                     const std::string& extra = "") {
    y << "  " << name << ":\n";
    y << "    image: ${CONTINUUM_IMAGE:-continuum:latest}\n";
    y << "    command: " << flow_list(command) << "\n";
    if (opt.discovery_server && name != "discovery")
      y << "    environment:\n      ROS_DISCOVERY_SERVER: " << quoted(server_ip + ":11811") << "\n";
    const std::string id = identity(name);
    if (!in_image || !id.empty()) y << "    volumes:\n";
    if (!in_image) y << "      - " << quoted(cfg_abs.string() + ":" + cfg_in + ":ro") << "\n";
    if (!id.empty())
      y << "      - "
        << quoted((fs::path(opt.pki) / id).string() + ":" + image_pki + "/" + id + ":ro") << "\n";
    if (name == "discovery")
      y << "    networks:\n      team:\n        ipv4_address: " << server_ip << "\n";
    else
      y << "    networks: [team]\n";
    // Every check is a process started in the container, for the whole run:
    // only where it says more than "running", and not too often on a loaded host.
    if (!health.empty())
      y << "    healthcheck:\n      test: " << flow_list(health) << "\n"
        << "      interval: 2s\n      timeout: 2s\n      retries: 30\n";
    if (!depends.empty()) {
      y << "    depends_on:\n";
      for (const auto& [d, cond] : depends)
        y << "      " << d << ":\n        condition: " << cond << "\n";
    }
    y << extra;
  };
  y << "# docker-compose file for the team of " << config_arg << " (" << cfg.agents.size()
    << " agents), written by\n"
    << "#   continuum-launch " << config_arg << " --emit-compose FILE"
    << (opt.discovery_server ? " --discovery-server" : "")
    << (opt.time_mode == TimeMode::kRealtime ? " --realtime" : "")
    << (opt.secure ? " --secure --pki " + opt.pki : std::string());
  for (const auto& s : opt.sets) y << " --set " << s;
  y << "\n# Regenerate it rather than editing it (docs/deploy.md). Build the image first,\n"
    << "# from the repository root:\n"
    << "#   docker build -f docker/Dockerfile -t continuum .\n"
    << "# then fly; the exit status is the monitor's verdict (0 held, 1 violated):\n"
    << "#   docker-compose -f FILE up --exit-code-from monitor\n"
    << "#   docker-compose -f FILE down\n"
    << "# Every service has its own network namespace on the bridge network `team`;\n"
    << "# DDS runs over UDPv4 only (dds_multihost.xml: no shared memory between containers).\n"
    << "version: \"2.4\"\n"
    << "services:\n";
  std::vector<std::pair<std::string, std::string>> base;
  if (opt.discovery_server) {
    base.emplace_back("discovery", "service_started");
    service("discovery", {"fast-discovery-server", "-i", "0", "-l", "0.0.0.0", "-p", "11811"}, {},
            {},
            "    environment:\n      FASTRTPS_DEFAULT_PROFILES_FILE: " + quoted(profile) +
                "\n    stop_signal: SIGINT  # SIGTERM would kill it without its shutdown\n");
  }
  // --json: the sim's statistics (real-time factor) go to the log when it stops.
  std::vector<std::string> sim{"continuum-sim", "--truth-readers", "1", "--json"};
  if (opt.time_mode == TimeMode::kRealtime) sim.push_back("--realtime");
  service("sim", secured(args(sim), "sim"), {}, base);
  std::vector<std::pair<std::string, std::string>> team = base;
  team.emplace_back("sim", "service_started");
  for (const auto& a : cfg.agents) {
    const std::string id = std::to_string(a.id);
    std::vector<std::string> agent{"continuum-agent", "--id", id, "--matched-file",
                                   "/tmp/matched.json"};
    if (opt.time_mode == TimeMode::kRealtime) agent.push_back("--realtime");
    // Healthy once it has matched its in-neighbours' state topics.
    service("agent" + id, secured(args(agent), "agent" + id),
            {"CMD", "test", "-f", "/tmp/matched.json"}, base);
    team.emplace_back("agent" + id, "service_healthy");
  }
  // The MissionCommand goes out once the sim, every agent and the monitor have
  // matched it; it must not end before the monitor (up --exit-code-from stops
  // everything when any service ends).
  std::vector<std::string> mission{"continuum-launch", cfg_in, "--mission-only", "--domain", domain,
                                   "--dds-profile",    profile};
  for (const auto& s : opt.sets) mission.insert(mission.end(), {"--set", s});
  if (opt.secure) mission.insert(mission.end(), {"--secure", "--pki", image_pki});
  service("mission", mission, {}, team);
  // Last: the simulator ticks once the monitor's ground-truth reader is there,
  // so no container is still being created while the team flies (a stall of
  // the whole host in real time). The summary table on stdout, where
  // `docker-compose up` shows it; the JSON in the container (docker cp).
  team.emplace_back("mission", "service_started");
  service("monitor",
          secured(args({"continuum-monitor", "--no-live", "--ready-file", "/tmp/monitor.ready",
                        "--json-file", "/tmp/summary.json"}),
                  "monitor"),
          {"CMD", "test", "-f", "/tmp/monitor.ready"}, team);
  y << "networks:\n  team:\n    driver: bridge\n";
  if (opt.discovery_server) y << "    ipam:\n      config:\n        - subnet: " << subnet << "\n";
  return y.str();
}

int exit_code_from_monitor(const ExitStatus& s) {
  if (s.kind == ExitStatus::Kind::kExited &&
      (s.code == kExitHeld || s.code == kExitViolated || s.code == kExitBadInput))
    return s.code;
  return kExitFailure;
}

const char* to_string(Outcome o) {
  switch (o) {
    case Outcome::kFlightEnded:
      return "flight_ended";
    case Outcome::kAgentFailed:
      return "agent_failed";
    case Outcome::kChildFailed:
      return "child_failed";
    case Outcome::kTimeout:
      return "timeout";
    case Outcome::kInterrupted:
      return "interrupted";
    case Outcome::kSpawnFailed:
      return "spawn_failed";
    case Outcome::kStartupTimeout:
      return "startup_timeout";
  }
  return "spawn_failed";
}

int exit_status(const RunEnd& e) {
  if (e.interrupted) return kExitInterrupted;
  int code = kExitFailure;
  if (e.outcome == Outcome::kFlightEnded || e.outcome == Outcome::kAgentFailed)
    code = e.others_clean ? e.monitor_code : kExitFailure;
  if (e.agent_died && code != kExitBadInput) code = kExitFailure;
  if (e.plot_failed && code == kExitHeld) code = kExitFailure;
  return code;
}

nlohmann::json lost_clearance_json(const TeamConfig& cfg, const nlohmann::json& sim,
                                   double mission_start_s) {
  nlohmann::json out = nlohmann::json::array();
  if (!sim.is_object() || !sim.contains("lost_agents") || !sim["lost_agents"].is_object())
    return out;
  std::vector<std::pair<double, int>> losses;
  for (const auto& [id, t] : sim["lost_agents"].items())
    if (t.is_number()) losses.emplace_back(t.get<double>(), std::stoi(id));
  std::sort(losses.begin(), losses.end());
  std::vector<int> ids;
  std::vector<double> times;
  for (const auto& [t, id] : losses) {
    ids.push_back(id);
    times.push_back(t);
    try {
      const LostClearance c = lost_clearance(cfg, ids, times, mission_start_s);
      out.push_back(
          {{"agent", id},
           {"lost_at_s", t},
           {"clear", c.clear},
           {"clearance_m", c.closest_agent ? nlohmann::json(c.clearance_m) : nullptr},
           {"required_m", c.required_m},
           {"closest_agent", c.closest_agent},
           {"closest_at_s", c.closest_at_s},
           {"hold_clearance_m", c.closest_agent ? nlohmann::json(c.hold_clearance_m) : nullptr}});
    } catch (const std::exception& e) {
      out.push_back({{"agent", id}, {"lost_at_s", t}, {"error", e.what()}});
    }
  }
  return out;
}

nlohmann::json read_json_file(const std::string& path, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    if (error) *error = "cannot read " + path;
    return nullptr;
  }
  try {
    nlohmann::json j = nlohmann::json::parse(in);
    if (!j.is_object()) {
      if (error) *error = path + ": not a JSON object";
      return nullptr;
    }
    return j;
  } catch (const nlohmann::json::exception& e) {
    if (error) *error = path + ": " + e.what();
    return nullptr;
  }
}

nlohmann::json usage_json(const std::vector<std::pair<std::string, Usage>>& usage) {
  std::map<std::string, std::vector<Usage>> by_kind;
  for (const auto& [name, u] : usage) by_kind[name.substr(0, name.find(' '))].push_back(u);
  nlohmann::json j = nlohmann::json::object();
  for (auto& [kind, v] : by_kind) {
    double total = 0.0, busiest = 0.0;
    long voluntary = 0, involuntary = 0;
    std::vector<long> rss;
    for (const Usage& u : v) {
      voluntary += u.voluntary_switches;
      involuntary += u.involuntary_switches;
      total += u.cpu_s();
      busiest = std::max(busiest, u.cpu_s());
      rss.push_back(u.max_rss_kb);
    }
    std::sort(rss.begin(), rss.end());
    j[kind] = {{"count", v.size()},
               {"cpu_s_total", total},
               {"cpu_s_max", busiest},
               {"max_rss_kb_max", rss.back()},
               {"max_rss_kb_median", rss[rss.size() / 2]},
               {"voluntary_switches", voluntary},
               {"involuntary_switches", involuntary}};
  }
  return j;
}

nlohmann::json result_json(const RunResult& r) {
  auto from_sim = [&](const char* key) -> nlohmann::json {
    if (r.sim.is_object() && r.sim.contains(key)) return r.sim[key];
    return nullptr;
  };
  nlohmann::json j;
  j["sim_time_s"] = from_sim("sim_time_s");
  j["wall_time_s"] = from_sim("wall_time_s");
  j["real_time_factor"] = from_sim("real_time_factor");
  j["domain"] = r.domain;
  j["agents"] = r.monitor.is_object() && r.monitor.contains("agents") ? r.monitor["agents"]
                                                                      : nlohmann::json(nullptr);
  j["monitor"] = r.monitor;
  j["sim"] = r.sim;
  nlohmann::json procs = nlohmann::json::object();
  for (const auto& [name, how] : r.processes) procs[name] = how;
  j["processes"] = procs;
  j["resources"] = usage_json(r.usage);
  j["outcome"] = r.outcome;
  j["exit_status"] = r.exit_status;
  j["startup"] = r.startup;
  if (!r.discovery.is_null()) j["discovery"] = r.discovery;
  j["lost_clearance"] = r.lost_clearance;
  j["mission"] = {{"takeoff_time_s", r.takeoff_time_s},
                  {"mission_start_time_s", r.mission_start_time_s},
                  {"config_fingerprint", r.config_fingerprint}};
  return j;
}

std::string summarise_ends(const std::vector<std::pair<std::string, std::string>>& processes) {
  const auto is_agent = [](const std::string& name) { return name.rfind("agent ", 0) == 0; };
  std::map<std::string, int> agent_ends;  // how -> count
  for (const auto& [name, how] : processes)
    if (is_agent(name)) ++agent_ends[how];
  std::string common;
  int common_count = 0;
  for (const auto& [how, n] : agent_ends)
    if (n > common_count) common = how, common_count = n;
  std::string out;
  const auto add = [&out](const std::string& part) { out += (out.empty() ? "" : "; ") + part; };
  bool counted = false;
  for (const auto& [name, how] : processes) {
    if (!is_agent(name) || common_count < 2 || how != common) {
      add(name + " " + how);
    } else if (!counted) {
      add(std::to_string(common_count) + " agents " + common);
      counted = true;
    }
  }
  return out;
}

}  // namespace continuum::launch
