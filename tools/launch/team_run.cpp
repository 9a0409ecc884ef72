#include "team_run.hpp"

#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <thread>

#include "continuum/dds/grants.hpp"
#include "continuum/dds/topics.hpp"
#include "continuum/team.hpp"

namespace continuum::launch {

namespace fs = std::filesystem;

std::string fmt_s(double v) {
  std::ostringstream os;
  os.precision(3);
  os << std::fixed << v;
  return os.str();
}

bool is_interrupt(int sig) { return sig == SIGINT || sig == SIGTERM || sig == SIGHUP; }

std::string operator_dir(const std::string& pki) {
  return pki.empty() ? std::string() : (fs::path(pki) / dds::kOperatorIdentity).string();
}

Launcher::Launcher(const Options& opt, TeamConfig cfg, SignalWatch& signals)
    : Launcher(opt, std::move(cfg), signals, opt.json ? STDERR_FILENO : STDOUT_FILENO,
               STDERR_FILENO) {}

Launcher::Launcher(const Options& opt, TeamConfig cfg, SignalWatch& signals, int out_fd, int err_fd)
    : opt_(opt),
      cfg_(std::move(cfg)),
      signals_(signals),
      team_(out_fd, err_fd),
      grace_(
          std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(opt.grace_s))) {
}

void Launcher::stop(const std::vector<Child*>& which, int sig) {
  std::vector<Child*> running;
  for (auto* c : which)
    if (c->running()) running.push_back(c);
  if (running.empty()) return;
  team_.stop(running, sig, grace_, &signals_, [this](int s) {
    if (!is_interrupt(s)) return false;
    if (!interrupted_) say("interrupted during shutdown; killing what is left");
    interrupted_ = true;
    return true;
  });
  report_kills(running, sig);
}

void Launcher::report_kills(const std::vector<Child*>& which, int sig) {
  for (auto* c : which)
    if (c->status().kind == ExitStatus::Kind::kSignaled && c->status().signal == SIGKILL)
      say(c->name() + " did not stop within " + fmt_s(opt_.grace_s) + " s of " + signal_name(sig) +
          "; killed");
}

namespace {

// Shared-memory files left by Fast DDS processes that were killed (kill -9
// skips their cleanup). `fastdds shm clean` removes only segments and ports
// whose lock no live process holds, so other teams' files are safe. Best
// effort: without the tool, or if it fails, the run goes on (Fast DDS 2.9
// itself recovers ports whose owner died, this only keeps /dev/shm small).
void clean_dead_shm() {
  const std::string exe = find_executable("fastdds", "");
  if (exe.empty()) return;
  try {
    Child c = Child::spawn({"fastdds shm clean", {exe, "shm", "clean"}, {}});
    while (!c.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  } catch (const SpawnError&) {
  }
}

}  // namespace

int Launcher::run(int domain, const std::string& bin_dir, const std::string& dds_profile,
                  const Deployment& dep) {
  Run r(startup_waits(opt_, cfg_));
  spawn(r, domain, bin_dir, dds_profile, dep);
  wait_until_ready(r);
  send_mission(r, domain);
  supervise(r);
  return tear_down(r, bin_dir);
}

// Spawns the team (sim, agents, monitor, the discovery server if any).
void Launcher::spawn(Run& r, int domain, const std::string& bin_dir, const std::string& dds_profile,
                     const Deployment& dep) {
  if (!std::getenv("CONTINUUM_NO_SHM_CLEAN")) clean_dead_shm();
  r.files = RunFiles{r.tmp.path() + "/sim_stats.json", r.tmp.path() + "/monitor.json", opt_.log,
                     r.tmp.path() + "/monitor.ready", r.tmp.path()};
  if (r.files.log.empty() && !opt_.plot_dir.empty()) r.files.log = r.tmp.path() + "/flight.csv";
  const bool monitor_live = !opt_.no_monitor_live && !opt_.json && ::isatty(STDOUT_FILENO);

  r.result.domain = domain;
  r.result.takeoff_time_s = opt_.takeoff_at_s;
  r.result.mission_start_time_s =
      opt_.start_at_s.value_or(default_start_at_s(cfg_, opt_.takeoff_at_s));
  r.result.config_fingerprint = cfg_.fingerprint;
  r.pki = dep.pki;

  r.commands = team_commands(opt_, cfg_, bin_dir, domain, dds_profile, r.files, monitor_live, dep);
  const auto& commands = r.commands;
  r.started = Clock::now();
  r.deadline = r.started + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(opt_.timeout_s));

  try {
    for (const auto& spawn_cmd : commands) {
      Child& c = team_.spawn(spawn_cmd);
      (spawn_cmd.name == "sim"         ? r.sim
       : spawn_cmd.name == "monitor"   ? r.monitor
       : spawn_cmd.name == "discovery" ? r.discovery
                                       : r.agents)
          .push_back(&c);
      // Spawning a large team takes seconds on a loaded machine.
      if (auto line = r.watch.spawning(r.elapsed_s(), startup_state(r))) say(*line);
    }
    if (!r.discovery.empty())
      say("discovery server on " + discovery_env(dep) +
          (opt_.netns.empty() ? "" : " (" + netns_name(opt_.netns, "discovery") + ")"));
  } catch (const SpawnError& e) {
    r.failure = e.what();
  }
}

bool Launcher::pump_before_flight(Run& r, Clock::duration timeout, bool finish) {
  auto ev = team_.step(timeout, &signals_);
  const bool interrupt = std::any_of(ev.signals.begin(), ev.signals.end(), is_interrupt);
  if (finish && (interrupt || !ev.exited.empty()))
    say(r.watch.finish(r.elapsed_s(), startup_state(r)));
  if (interrupt) {
    r.outcome = Outcome::kInterrupted;
    interrupted_ = true;
    r.ended_early = true;
    return false;
  }
  if (!ev.exited.empty()) {
    r.outcome = Outcome::kChildFailed;
    say(ev.exited.front()->name() + " " + ev.exited.front()->status().describe() +
        " before the flight started; tearing the team down");
    r.ended_early = true;
    return false;
  }
  return true;
}

// Where each agent and the monitor are on their way to the flight.
StartupState Launcher::startup_state(const Run& r) const {
  StartupState s;
  // r.agents holds the agents spawned so far, in config order (team_commands).
  for (std::size_t i = 0; i < cfg_.agents.size(); ++i) {
    const int id = cfg_.agents[i].id;
    const Child* child = i < r.agents.size() ? r.agents[i] : nullptr;
    s.agents.push_back(startup_of(id, child, child && fs::exists(matched_file(r.files, id))));
  }
  s.monitor = startup_of(0, r.monitor.empty() ? nullptr : r.monitor.front(),
                         fs::exists(r.files.monitor_ready));
  return s;
}

void Launcher::restart(Run& r, int id) {
  std::size_t index = 0;
  if (id != 0)
    while (index < cfg_.agents.size() && cfg_.agents[index].id != id) ++index;
  Child*& slot = id == 0 ? r.monitor.front() : r.agents.at(index);
  const std::string name = slot->name();
  const SpawnOptions* cmd = nullptr;
  for (const auto& c : r.commands)
    if (c.name == name) cmd = &c;
  say(name + " has not matched what it waits for after " +
      fmt_s(r.watch.restarts().options().after_s) + " s: restarting it (restart " +
      std::to_string(r.watch.restarts().restarts(id)) +
      "; Fast DDS 2.9.1 can leave a secured pair unauthenticated for good, docs/security.md)");
  stop({slot}, SIGTERM);
  try {
    slot = &team_.spawn(*cmd);
  } catch (const SpawnError& e) {
    say(std::string("cannot restart ") + name + ": " + e.what() + "; tearing the team down");
    r.outcome = Outcome::kChildFailed;
    r.ended_early = true;
  }
}

// Waits until every agent has matched the teammates it waits for and the
// monitor the team, reporting progress and restarting what stays unmatched.
void Launcher::wait_until_ready(Run& r) {
  if (!r.failure.empty()) {
    say(r.watch.finish(r.elapsed_s(), startup_state(r)));  // who could not be started
  } else {
    // The monitor must see the flight from its first sample: in lockstep nothing
    // moves before the MissionCommand, so it goes out once the monitor has matched.
    for (;;) {
      const StartupState s = startup_state(r);
      const auto step = r.watch.look(r.elapsed_s(), s);
      if (step.line) say(*step.line);
      if (step.verdict == StartupWatch::Verdict::kReady) break;
      if (step.verdict == StartupWatch::Verdict::kTimedOut) {
        r.outcome = Outcome::kStartupTimeout;
        say("the team did not match within " + fmt_s(r.watch.timeout_s()) +
            " s (--startup-timeout); tearing the team down");
        r.ended_early = true;
        break;
      }
      for (int id : step.restart)
        if (restart(r, id); r.ended_early) break;
      if (r.ended_early) break;
      if (!pump_before_flight(r, std::chrono::milliseconds(20), true)) break;
    }
  }
  r.result.startup = r.watch.json();
}

// Our own participant: it carries the MissionCommand for the whole run
// (transient local, so a process that joins late still gets it).
void Launcher::send_mission(Run& r, int domain) {
  if (!r.failure.empty() || r.ended_early) return;
  try {
    // Transient local covers late joiners, but waiting for the team's readers
    // (bounded) first means the command does not depend on history at all.
    // Secured, also every handshake settled: a reader count can still hold a
    // reader of a participant that renewed, while the pair with its
    // successor never authenticates (docs/security.md).
    const std::size_t expected = r.agents.size() + r.sim.size() + r.monitor.size();
    r.sender =
        std::make_unique<MissionSender>(domain, operator_dir(r.pki), expected, r.waits.mission,
                                        [this](const std::string& s) { say(s); });
    // Pumping, not sleeping: a child blocked on a full stdout/stderr pipe
    // sends nothing, and once its peers' leases expire on their side only,
    // Fast DDS 2.9.1 never authenticates it again (docs/security.md).
    r.cmd = mission_command(cfg_, r.result.takeoff_time_s, r.result.mission_start_time_s);
    // The state readers go on the participant the send ends with.
    auto pump = [&] { return pump_before_flight(r, std::chrono::milliseconds(10)); };
    auto readers = [&] {
      r.injector = std::make_unique<FaultInjector>(r.sender->participant());
      if (opt_.time_mode != TimeMode::kRealtime) return;
      for (const auto& a : cfg_.agents)
        r.state_readers.push_back(std::make_unique<StateReader>(
            r.sender->participant(), dds::topics::state(a.id), dds::Qos::kLossless,
            [&r, id = a.id](const msg::AgentState& s) {
              std::lock_guard<std::mutex> lock(r.modes_mutex);
              r.modes[id] = static_cast<FlightMode>(s.mode());
            }));
    };
    switch (r.sender->send(r.cmd, pump, readers)) {
      case MissionSender::Sent::kAbandoned:
        return;
      case MissionSender::Sent::kRefused:
        r.failure = "Fast DDS refused the MissionCommand";
        break;
      case MissionSender::Sent::kWritten:
        break;
    }
  } catch (const dds::DdsError& e) {
    r.failure = std::string("DDS: ") + e.what();
  }
  if (r.failure.empty())
    say("domain " + std::to_string(domain) + ", " + std::to_string(r.agents.size()) +
        " agents; take-off at " + fmt_s(r.result.takeoff_time_s) + " s, mission start at " +
        fmt_s(r.result.mission_start_time_s) + " s (sim time)");
}

}  // namespace continuum::launch
