#include "launch_team.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <iostream>

#include "continuum/dds/dds.hpp"
#include "mission_sender.hpp"
#include "preflight.hpp"
#include "team_run.hpp"

namespace continuum::launch {

namespace {

void say(const std::string& s) { std::cerr << "continuum-launch: " << s << std::endl; }

LaunchEnd refused(const Refusal& r) {
  LaunchEnd e;
  e.exit_status = r.exit_status;
  e.refusal = r.message;
  return e;
}

LaunchEnd ended(int code) {
  LaunchEnd e;
  e.exit_status = code;
  return e;
}

// --mission-only (the compose file's mission service): the MissionCommand once
// every process of the team has matched it, then stay, because it is latched
// (transient local) for a process that restarts, until SIGINT / SIGTERM.
int mission_only(const Options& opt, const TeamConfig& cfg, SignalWatch& signals) {
  const int domain = opt.domain.value_or(0);
  const double takeoff = opt.takeoff_at_s;
  const double start = opt.start_at_s.value_or(default_start_at_s(cfg, takeoff));
  const std::size_t expected = cfg.agents.size() + 2;  // the agents, the sim, the monitor
  auto interrupted = [&](int wait_ms) {
    pollfd p{signals.fd(), POLLIN, 0};
    if (::poll(&p, 1, wait_ms) <= 0) return false;
    const auto sigs = signals.take();
    return std::any_of(sigs.begin(), sigs.end(), is_interrupt);
  };
  try {
    MissionSender sender(domain, operator_dir(opt.pki), expected, mission_only_wait(opt, cfg), say);
    say("domain " + std::to_string(domain) + ": waiting for the team's " +
        std::to_string(expected) + " readers of the MissionCommand");
    const auto sent =
        sender.send(mission_command(cfg, takeoff, start), [&] { return !interrupted(20); });
    if (sent == MissionSender::Sent::kAbandoned) return 0;
    if (sent == MissionSender::Sent::kRefused) {
      say("Fast DDS refused the MissionCommand");
      return kExitFailure;
    }
    say("MissionCommand sent: take-off at " + fmt_s(takeoff) + " s, mission start at " +
        fmt_s(start) + " s (sim time)");
    while (!interrupted(1000)) {
    }
  } catch (const dds::DdsError& e) {
    say(std::string("DDS: ") + e.what());
    return kExitFailure;
  }
  return 0;
}

}  // namespace

LaunchEnd launch_team(Options opt, TeamConfig cfg, SignalWatch& signals,
                      const LaunchOutput& output) {
  std::optional<TempDir> run_pki;  // a PKI made for this run, removed at the end
  if (!opt.emit_compose.empty())
    if (const std::string err = prepare_output_paths(opt); !err.empty()) return refused({err});
  if (auto r = secure_options(opt, cfg, run_pki)) return refused(*r);
  // After secure_options(), which knows whether the team is secured. A compose
  // file's image has the server (docker/Dockerfile installs fastdds-tools).
  const DiscoveryChoice discovery = choose_discovery(
      {cfg.agents.size(), opt.discovery, opt.secure,
       !opt.emit_compose.empty() || !find_discovery_server().empty(), opt.mission_only});
  opt.discovery_server = discovery.server;
  if (!opt.mission_only) say("discovery: " + discovery.line());
  if (!opt.emit_compose.empty()) {
    if (auto r = emit_compose(opt, cfg)) return refused(*r);
    say("wrote " + opt.emit_compose + " (" + std::to_string(cfg.agents.size()) +
        " agents); run it with docker-compose -f " + opt.emit_compose +
        " up --exit-code-from monitor");
    return ended(0);
  }
  const std::string bin_dir = opt.bin_dir.empty() ? self_dir() : opt.bin_dir;
  if (!opt.mission_only)
    if (auto r = check_programs(bin_dir)) return refused(*r);
  if (auto r = check_foxglove(opt)) return refused(*r);
  std::string profile;
  if (auto r = use_dds_profile(opt, profile)) return refused(*r);
  if (opt.mission_only) {
    if (auto r = check_identities(opt, cfg, opt.domain.value_or(0))) return refused(*r);
    return ended(mission_only(opt, cfg, signals));
  }

  Deployment dep;
  if (auto r = deployment(opt, cfg, dep)) return refused(*r);
  std::optional<DomainLock> lock;
  if (auto r = lock_domain(opt, cfg, lock)) return refused(*r);
  if (auto r = check_identities(opt, cfg, lock->id())) return refused(*r);
  // Last of the checks, so that a refusal above leaves no directory behind.
  if (const std::string err = prepare_output_paths(opt); !err.empty()) return refused({err});
  dep.pki = opt.secure ? opt.pki : std::string();
  try {
    const int out_fd = output.out_fd >= 0 ? output.out_fd
                       : opt.json         ? STDERR_FILENO
                                          : STDOUT_FILENO;
    const int err_fd = output.err_fd >= 0 ? output.err_fd : STDERR_FILENO;
    Launcher launcher(opt, std::move(cfg), signals, out_fd, err_fd);
    LaunchEnd e;
    e.exit_status = launcher.run(lock->id(), bin_dir, profile, dep);
    e.result = launcher.result();
    if (e.result) e.result->discovery = discovery.json(opt.discovery);
    return e;
  } catch (const std::exception& e) {
    return refused({e.what(), kExitFailure});
  }
}

}  // namespace continuum::launch
