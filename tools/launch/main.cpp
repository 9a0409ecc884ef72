// continuum-launch: starts a team (sim, agents, monitor), sends the
// MissionCommand, waits for the monitor's verdict and tears everything down.
// Exit statuses and the flow are described in docs/launch.md. This file only
// parses and dispatches: the checks are preflight.hpp's, the run team_run.hpp's.
#include <poll.h>

#include <algorithm>
#include <csignal>
#include <iostream>
#include <memory>
#include <optional>

#include "continuum/config.hpp"
#include "continuum/dds/dds.hpp"
#include "launcher.hpp"
#include "mission_sender.hpp"
#include "preflight.hpp"
#include "process.hpp"
#include "team_run.hpp"

namespace cl = continuum::launch;

namespace {

void say(const std::string& s) { std::cerr << "continuum-launch: " << s << std::endl; }

int refuse(const cl::Refusal& r) {
  std::cerr << "continuum-launch: " << r.message << "\n";
  return r.exit_status;
}

// --mission-only (the compose file's mission service): the MissionCommand once
// every process of the team has matched it, then stay, because it is latched
// (transient local) for a process that restarts, until SIGINT / SIGTERM.
int mission_only(const cl::Options& opt, const continuum::TeamConfig& cfg,
                 cl::SignalWatch& signals) {
  const int domain = opt.domain.value_or(0);
  const double takeoff = opt.takeoff_at_s;
  const double start = opt.start_at_s.value_or(cl::default_start_at_s(cfg, takeoff));
  const std::size_t expected = cfg.agents.size() + 2;  // the agents, the sim, the monitor
  auto interrupted = [&](int wait_ms) {
    pollfd p{signals.fd(), POLLIN, 0};
    if (::poll(&p, 1, wait_ms) <= 0) return false;
    const auto sigs = signals.take();
    return std::any_of(sigs.begin(), sigs.end(), cl::is_interrupt);
  };
  try {
    cl::MissionSender sender(domain, cl::operator_dir(opt.pki), expected,
                             cl::mission_only_wait(opt, cfg), say);
    say("domain " + std::to_string(domain) + ": waiting for the team's " +
        std::to_string(expected) + " readers of the MissionCommand");
    const auto sent =
        sender.send(cl::mission_command(cfg, takeoff, start), [&] { return !interrupted(20); });
    if (sent == cl::MissionSender::Sent::kAbandoned) return 0;
    if (sent == cl::MissionSender::Sent::kRefused) {
      say("Fast DDS refused the MissionCommand");
      return cl::kExitFailure;
    }
    say("MissionCommand sent: take-off at " + cl::fmt_s(takeoff) + " s, mission start at " +
        cl::fmt_s(start) + " s (sim time)");
    while (!interrupted(1000)) {
    }
  } catch (const continuum::dds::DdsError& e) {
    say(std::string("DDS: ") + e.what());
    return cl::kExitFailure;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  // Before any thread exists (Fast DDS makes many): every thread inherits the
  // mask, so these signals reach us only through the signalfd.
  std::unique_ptr<cl::SignalWatch> signals;
  try {
    signals =
        std::make_unique<cl::SignalWatch>(std::initializer_list<int>{SIGINT, SIGTERM, SIGHUP});
  } catch (const std::exception& e) {
    return refuse({e.what(), cl::kExitFailure});
  }
  std::signal(SIGPIPE, SIG_IGN);  // a closed stdout must not kill us before the teardown

  int exit_code = 0;
  auto opt = cl::parse_options(argc, argv, exit_code);
  if (!opt) return exit_code;
  continuum::TeamConfig cfg;
  try {
    cfg = continuum::load_team_config(opt->config, opt->sets);
  } catch (const continuum::yaml::ConfigError& e) {
    std::cerr << e.what() << "\n";
    return cl::kExitBadInput;
  }

  std::optional<cl::TempDir> run_pki;  // a PKI made for this run, removed at the end
  if (!opt->emit_compose.empty())
    if (const std::string err = cl::prepare_output_paths(*opt); !err.empty()) return refuse({err});
  if (auto r = cl::secure_options(*opt, cfg, run_pki)) return refuse(*r);
  if (!opt->emit_compose.empty()) {
    if (auto r = cl::emit_compose(*opt, cfg)) return refuse(*r);
    say("wrote " + opt->emit_compose + " (" + std::to_string(cfg.agents.size()) +
        " agents); run it with docker-compose -f " + opt->emit_compose +
        " up --exit-code-from monitor");
    return 0;
  }
  const std::string bin_dir = opt->bin_dir.empty() ? cl::self_dir() : opt->bin_dir;
  if (!opt->mission_only)
    if (auto r = cl::check_programs(bin_dir)) return refuse(*r);
  if (auto r = cl::check_foxglove(*opt)) return refuse(*r);
  std::string profile;
  if (auto r = cl::use_dds_profile(*opt, profile)) return refuse(*r);
  if (opt->mission_only) {
    if (auto r = cl::check_identities(*opt, cfg, opt->domain.value_or(0))) return refuse(*r);
    return mission_only(*opt, cfg, *signals);
  }

  cl::Deployment dep;
  if (auto r = cl::deployment(*opt, cfg, dep)) return refuse(*r);
  std::optional<cl::DomainLock> lock;
  if (auto r = cl::lock_domain(*opt, cfg, lock)) return refuse(*r);
  if (auto r = cl::check_identities(*opt, cfg, lock->id())) return refuse(*r);
  // Last of the checks, so that a refusal above leaves no directory behind.
  if (const std::string err = cl::prepare_output_paths(*opt); !err.empty()) return refuse({err});
  dep.pki = opt->secure ? opt->pki : std::string();
  try {
    cl::Launcher launcher(*opt, std::move(cfg), *signals);
    return launcher.run(lock->id(), bin_dir, profile, dep);
  } catch (const std::exception& e) {
    return refuse({e.what(), cl::kExitFailure});
  }
}
