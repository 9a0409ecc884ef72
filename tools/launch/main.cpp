// continuum-launch: starts a team (sim, agents, monitor), sends the
// MissionCommand, waits for the monitor's verdict and tears everything down.
// Exit statuses and the flow are described in docs/launch.md.
#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include "continuum/config.hpp"
#include "continuum/dds/dds.hpp"
#include "continuum/dds/grants.hpp"
#include "continuum/dds/ports.hpp"
#include "continuum/dds/security.hpp"
#include "continuum/dds/topics.hpp"
#include "continuum/handshakes.hpp"
#include "continuum/peer_health.hpp"
#include "continuum/team.hpp"
#include "continuumPubSubTypes.h"
#include "launcher.hpp"
#include "pki.hpp"
#include "process.hpp"
#include "startup.hpp"

namespace cdds = continuum::dds;
namespace cl = continuum::launch;
namespace fs = std::filesystem;

namespace {

// Above this many agents multicast discovery costs more than the discovery
// server (bench_scale: 50 agents 1.27x against 1.57x, 100 agents 0.27x
// against 0.52x; at 20 the two are even).
constexpr std::size_t kLargeTeam = 20;

using MissionWriter =
    cdds::Writer<continuum::msg::MissionCommand, continuum::msg::MissionCommandPubSubType>;
using StateReader = cdds::Reader<continuum::msg::AgentState, continuum::msg::AgentStatePubSubType>;

// Every agent's latest flight mode, so that a Ctrl-C in real time can wait
// for the team to be down before stopping it.
struct TeamModes {
  std::mutex mutex;
  std::map<int, continuum::FlightMode> mode;
  bool all_down(const std::vector<int>& ids) {
    std::lock_guard<std::mutex> lock(mutex);
    for (int id : ids) {
      auto it = mode.find(id);
      if (it == mode.end()) continue;  // never heard of: nothing to wait for
      if (it->second != continuum::FlightMode::kLanded &&
          it->second != continuum::FlightMode::kIdle)
        return false;
    }
    return true;
  }
};

// continuum-plot draws a few PNGs from a CSV; this is far more than it needs.
constexpr auto kPlotTimeout = std::chrono::seconds(300);

std::string fmt_s(double v) {
  std::ostringstream os;
  os.precision(3);
  os << std::fixed << v;
  return os.str();
}

bool is_interrupt(int sig) { return sig == SIGINT || sig == SIGTERM || sig == SIGHUP; }

continuum::msg::MissionCommand mission_command(const continuum::TeamConfig& cfg, double takeoff_s,
                                               double start_s) {
  continuum::msg::MissionCommand cmd;
  cmd.seq(1);
  cmd.takeoff_time_s(takeoff_s);
  cmd.mission_start_time_s(start_s);
  cmd.land_now(false);
  cmd.config_fingerprint(cfg.fingerprint);
  return cmd;
}

// --mission-only (the compose file's mission service): the MissionCommand once
// every process of the team has matched it, then stay, because it is latched
// (transient local) for a process that restarts, until SIGINT / SIGTERM.
// The launcher's own identity in a secured team: the operator's, the only one
// allowed to publish the MissionCommand.
std::string operator_dir(const std::string& pki) {
  return pki.empty() ? std::string() : (fs::path(pki) / cdds::kOperatorIdentity).string();
}

int mission_only(const cl::Options& opt, const continuum::TeamConfig& cfg,
                 cl::SignalWatch& signals) {
  const int domain = opt.domain.value_or(0);
  const double takeoff = opt.takeoff_at_s;
  const double start = opt.start_at_s.value_or(cl::default_start_at_s(cfg, takeoff));
  const std::size_t expected = cfg.agents.size() + 2;  // the agents, the sim, the monitor
  auto say = [](const std::string& s) { std::cerr << "continuum-launch: " << s << std::endl; };
  auto interrupted = [&](int wait_ms) {
    pollfd p{signals.fd(), POLLIN, 0};
    if (::poll(&p, 1, wait_ms) <= 0) return false;
    const auto sigs = signals.take();
    return std::any_of(sigs.begin(), sigs.end(), is_interrupt);
  };
  try {
    auto participant =
        std::make_unique<cdds::Participant>(domain, "continuum-launch", operator_dir(opt.pki));
    auto writer =
        std::make_unique<MissionWriter>(*participant, cdds::topics::mission(), cdds::Qos::kLatched);
    say("domain " + std::to_string(domain) + ": waiting for the team's " +
        std::to_string(expected) + " readers of the MissionCommand");
    // Secured: every handshake settled too, and a new participant of ours
    // for one that stalls (docs/security.md); nothing was written yet.
    continuum::ParticipantRenewal renewal(
        {cfg.security.renew_after_s, opt.pki.empty() ? 0 : cfg.security.max_renewals});
    while (true) {
      const bool all = static_cast<std::size_t>(writer->matched()) >= expected;
      const bool out_of_renewals = renewal.renewals() >= renewal.options().max_renewals;
      if (all && (participant->stalled_handshakes(0.0).empty() || out_of_renewals)) break;
      if (interrupted(20)) return 0;
      if (!renewal.enabled()) continue;
      const auto stalled = participant->stalled_handshakes(renewal.options().after_s);
      if (!renewal.due(false, stalled.size())) continue;
      say(continuum::renewal_line(stalled, "the launcher's", renewal));
      writer.reset();
      participant.reset();
      participant =
          std::make_unique<cdds::Participant>(domain, "continuum-launch", operator_dir(opt.pki));
      writer = std::make_unique<MissionWriter>(*participant, cdds::topics::mission(),
                                               cdds::Qos::kLatched);
    }
    if (!writer->write(mission_command(cfg, takeoff, start))) {
      say("Fast DDS refused the MissionCommand");
      return cl::kExitFailure;
    }
    say("MissionCommand sent: take-off at " + fmt_s(takeoff) + " s, mission start at " +
        fmt_s(start) + " s (sim time)");
    while (!interrupted(1000)) {
    }
  } catch (const cdds::DdsError& e) {
    say(std::string("DDS: ") + e.what());
    return cl::kExitFailure;
  }
  return 0;
}

class Launcher {
 public:
  Launcher(const cl::Options& opt, continuum::TeamConfig cfg, cl::SignalWatch& signals)
      : opt_(opt),
        cfg_(std::move(cfg)),
        signals_(signals),
        team_(opt.json ? STDERR_FILENO : STDOUT_FILENO, STDERR_FILENO),
        grace_(std::chrono::duration_cast<cl::Clock::duration>(
            std::chrono::duration<double>(opt.grace_s))) {}

  int run(int domain, const std::string& bin_dir, const std::string& dds_profile,
          const cl::Deployment& dep);

 private:
  void say(const std::string& s) { team_.say("continuum-launch: " + s); }
  // Stops `which` with sig; a further Ctrl-C cuts the grace short.
  void stop(const std::vector<cl::Child*>& which, int sig);
  void report_kills(const std::vector<cl::Child*>& which, int sig);
  int plot(const std::string& bin_dir, const std::string& log);

  // What the four steps of run() share.
  struct Run {
    cl::TempDir tmp;
    cl::RunFiles files;
    cl::RunResult result;
    cl::Outcome outcome = cl::Outcome::kSpawnFailed;
    cl::Clock::time_point deadline;
    cl::Clock::time_point started;  ///< the first spawn
    cl::StartupProgress progress;
    double elapsed_s() const {
      return std::chrono::duration<double>(cl::Clock::now() - started).count();
    }
    std::vector<cl::Child*> sim, agents, monitor, discovery;
    std::string failure;  ///< why the team could not start or get its mission
    bool ended_early = false;
    // Our own participant: it carries the MissionCommand for the whole run.
    std::unique_ptr<cdds::Participant> participant;
    std::unique_ptr<MissionWriter> writer;
    TeamModes modes;
    std::vector<std::unique_ptr<StateReader>> state_readers;
    continuum::msg::MissionCommand cmd;
    std::vector<cl::Child*> dead_agents;
    std::string pki;  ///< secured: the team's PKI (the launcher is its operator)
    std::vector<cl::SpawnOptions> commands;  ///< what spawn() started, in order
    cl::StuckRestarts restarts;              ///< secured: unmatched processes restarted
  };
  void spawn(Run& r, int domain, const std::string& bin_dir, const std::string& dds_profile,
             const cl::Deployment& dep);
  void wait_until_ready(Run& r, int domain);
  /// Pumps the children's output for `timeout`; false (and the run ended
  /// early) when a child exited or an interrupt came before the flight.
  bool pump_before_flight(Run& r, cl::Clock::duration timeout);
  cl::StartupState startup_state(const Run& r) const;
  /// Restarts agent `id` (0: the monitor) with the command it was started with.
  void restart(Run& r, int id);
  void supervise(Run& r);
  int tear_down(Run& r, const std::string& bin_dir);

  const cl::Options& opt_;
  continuum::TeamConfig cfg_;
  cl::SignalWatch& signals_;
  cl::Team team_;
  cl::Clock::duration grace_;
  bool interrupted_ = false;
};

void Launcher::stop(const std::vector<cl::Child*>& which, int sig) {
  std::vector<cl::Child*> running;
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

void Launcher::report_kills(const std::vector<cl::Child*>& which, int sig) {
  for (auto* c : which)
    if (c->status().kind == cl::ExitStatus::Kind::kSignaled && c->status().signal == SIGKILL)
      say(c->name() + " did not stop within " + fmt_s(opt_.grace_s) + " s of " +
          cl::signal_name(sig) + "; killed");
}

int Launcher::plot(const std::string& bin_dir, const std::string& log) {
  const std::string exe = cl::find_executable("continuum-plot", bin_dir);
  if (exe.empty()) {
    say("continuum-plot is not installed (not in " + bin_dir + " nor on PATH); skipping --plot");
    return 0;
  }
  std::error_code ec;
  if (!fs::exists(log, ec)) {
    say("no log " + log + " to plot; skipping --plot");
    return 0;
  }
  cl::Child* p = nullptr;
  try {
    p = &team_.spawn({"plot", {exe, log, "-o", opt_.plot_dir}, {}});
  } catch (const cl::SpawnError& e) {
    say(e.what());
    return cl::kExitFailure;
  }
  team_.wait_all({p}, cl::Clock::now() + kPlotTimeout, &signals_, [this](int s) {
    if (is_interrupt(s)) interrupted_ = true;
    return is_interrupt(s);
  });
  if (!p->status().success()) {
    say("plot " + p->status().describe());
    return cl::kExitFailure;
  }
  say("figures in " + opt_.plot_dir);
  return 0;
}

// Shared-memory files left by Fast DDS processes that were killed (kill -9
// skips their cleanup). `fastdds shm clean` removes only segments and ports
// whose lock no live process holds, so other teams' files are safe. Best
// effort: without the tool, or if it fails, the run goes on (Fast DDS 2.9
// itself recovers ports whose owner died, this only keeps /dev/shm small).
void clean_dead_shm() {
  const std::string exe = cl::find_executable("fastdds", "");
  if (exe.empty()) return;
  try {
    cl::Child c = cl::Child::spawn({"fastdds shm clean", {exe, "shm", "clean"}, {}});
    while (!c.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  } catch (const cl::SpawnError&) {
  }
}

int Launcher::run(int domain, const std::string& bin_dir, const std::string& dds_profile,
                  const cl::Deployment& dep) {
  Run r;
  spawn(r, domain, bin_dir, dds_profile, dep);
  wait_until_ready(r, domain);
  supervise(r);
  return tear_down(r, bin_dir);
}

// Spawns the team (sim, agents, monitor, the discovery server if any).
void Launcher::spawn(Run& r, int domain, const std::string& bin_dir, const std::string& dds_profile,
                     const cl::Deployment& dep) {
  if (!std::getenv("CONTINUUM_NO_SHM_CLEAN")) clean_dead_shm();
  r.files = cl::RunFiles{r.tmp.path() + "/sim_stats.json", r.tmp.path() + "/monitor.json", opt_.log,
                         r.tmp.path() + "/monitor.ready", r.tmp.path()};
  if (r.files.log.empty() && !opt_.plot_dir.empty()) r.files.log = r.tmp.path() + "/flight.csv";
  const bool monitor_live = !opt_.no_monitor_live && !opt_.json && ::isatty(STDOUT_FILENO);

  r.result.domain = domain;
  r.result.takeoff_time_s = opt_.takeoff_at_s;
  r.result.mission_start_time_s =
      opt_.start_at_s.value_or(cl::default_start_at_s(cfg_, opt_.takeoff_at_s));
  r.result.config_fingerprint = cfg_.fingerprint;
  r.pki = dep.pki;

  r.commands =
      cl::team_commands(opt_, cfg_, bin_dir, domain, dds_profile, r.files, monitor_live, dep);
  const auto& commands = r.commands;
  r.started = cl::Clock::now();
  r.deadline = r.started + std::chrono::duration_cast<cl::Clock::duration>(
                               std::chrono::duration<double>(opt_.timeout_s));

  try {
    for (const auto& spawn_cmd : commands) {
      cl::Child& c = team_.spawn(spawn_cmd);
      (spawn_cmd.name == "sim"         ? r.sim
       : spawn_cmd.name == "monitor"   ? r.monitor
       : spawn_cmd.name == "discovery" ? r.discovery
                                       : r.agents)
          .push_back(&c);
      // Spawning a large team takes seconds on a loaded machine.
      if (auto line = r.progress.update(r.elapsed_s(), startup_state(r))) say(*line);
    }
    if (!r.discovery.empty())
      say("discovery server on " + cl::discovery_env(dep) +
          (opt_.netns.empty() ? "" : " (" + cl::netns_name(opt_.netns, "discovery") + ")"));
  } catch (const cl::SpawnError& e) {
    r.failure = e.what();
  }
}

bool Launcher::pump_before_flight(Run& r, cl::Clock::duration timeout) {
  auto ev = team_.step(timeout, &signals_);
  if (std::any_of(ev.signals.begin(), ev.signals.end(), is_interrupt)) {
    r.outcome = cl::Outcome::kInterrupted;
    interrupted_ = true;
    r.ended_early = true;
    return false;
  }
  if (!ev.exited.empty()) {
    r.outcome = cl::Outcome::kChildFailed;
    say(ev.exited.front()->name() + " " + ev.exited.front()->status().describe() +
        " before the flight started; tearing the team down");
    r.ended_early = true;
    return false;
  }
  return true;
}

// Where each agent and the monitor are on their way to the flight.
cl::StartupState Launcher::startup_state(const Run& r) const {
  cl::StartupState s;
  // r.agents holds the agents spawned so far, in config order (team_commands).
  for (std::size_t i = 0; i < cfg_.agents.size(); ++i) {
    const int id = cfg_.agents[i].id;
    const cl::Child* child = i < r.agents.size() ? r.agents[i] : nullptr;
    s.agents.push_back(
        cl::startup_of(id, child, child && fs::exists(cl::matched_file(r.files, id))));
  }
  s.monitor = cl::startup_of(0, r.monitor.empty() ? nullptr : r.monitor.front(),
                             fs::exists(r.files.monitor_ready));
  return s;
}

void Launcher::restart(Run& r, int id) {
  std::size_t index = 0;
  if (id != 0)
    while (index < cfg_.agents.size() && cfg_.agents[index].id != id) ++index;
  cl::Child*& slot = id == 0 ? r.monitor.front() : r.agents.at(index);
  const std::string name = slot->name();
  const cl::SpawnOptions* cmd = nullptr;
  for (const auto& c : r.commands)
    if (c.name == name) cmd = &c;
  say(name + " has not matched what it waits for after " + fmt_s(r.restarts.options().after_s) +
      " s: restarting it (restart " + std::to_string(r.restarts.restarts(id)) +
      "; Fast DDS 2.9.1 can leave a secured pair unauthenticated for good, docs/security.md)");
  stop({slot}, SIGTERM);
  try {
    slot = &team_.spawn(*cmd);
  } catch (const cl::SpawnError& e) {
    say(std::string("cannot restart ") + name + ": " + e.what() + "; tearing the team down");
    r.outcome = cl::Outcome::kChildFailed;
    r.ended_early = true;
  }
}

// Waits until every agent has matched the teammates it waits for and the monitor the
// team, reporting progress, then sends the MissionCommand.
void Launcher::wait_until_ready(Run& r, int domain) {
  cl::StartupProgress& progress = r.progress;
  auto elapsed_s = [&r] { return r.elapsed_s(); };
  // The monitor must see the flight from its first sample: in lockstep nothing
  // moves before the MissionCommand, so it goes out once the monitor has matched.
  if (r.failure.empty()) {
    const double limit_s =
        opt_.startup_timeout_s.value_or(cl::default_startup_timeout_s(opt_, cfg_.agents.size()));
    for (;;) {
      const cl::StartupState s = startup_state(r);
      const double t = elapsed_s();
      if (cl::ready(s)) {
        say(progress.finish(t, s));
        break;
      }
      if (t > limit_s) {
        say(progress.finish(t, s));
        r.outcome = cl::Outcome::kStartupTimeout;
        say("the team did not match within " + fmt_s(limit_s) +
            " s (--startup-timeout); tearing the team down");
        r.ended_early = true;
        break;
      }
      if (auto line = progress.update(t, s)) say(*line);
      if (!r.pki.empty())
        for (int id : r.restarts.due(t, s))
          if (restart(r, id); r.ended_early) break;
      if (r.ended_early) break;
      auto ev = team_.step(std::chrono::milliseconds(20), &signals_);
      if (std::any_of(ev.signals.begin(), ev.signals.end(), is_interrupt)) {
        say(progress.finish(elapsed_s(), startup_state(r)));
        r.outcome = cl::Outcome::kInterrupted;
        interrupted_ = true;
        r.ended_early = true;
        break;
      }
      if (!ev.exited.empty()) {
        say(progress.finish(elapsed_s(), startup_state(r)));
        r.outcome = cl::Outcome::kChildFailed;
        say(ev.exited.front()->name() + " " + ev.exited.front()->status().describe() +
            " before the flight started; tearing the team down");
        r.ended_early = true;
        break;
      }
    }
  } else {
    say(progress.finish(elapsed_s(), startup_state(r)));  // who could not be started
  }
  r.result.startup = progress.json();
  r.result.startup["restarts"] = r.restarts.total();

  // Our own participant: it carries the MissionCommand for the whole run
  // (transient local, so a process that joins late still gets it).
  if (r.failure.empty() && !r.ended_early) {
    try {
      r.participant =
          std::make_unique<cdds::Participant>(domain, "continuum-launch", operator_dir(r.pki));
      r.writer = std::make_unique<MissionWriter>(*r.participant, cdds::topics::mission(),
                                                 cdds::Qos::kLatched);
      // Transient local covers late joiners, but waiting for the team's readers
      // (bounded) first means the command does not depend on history at all.
      const std::size_t expected = r.agents.size() + r.sim.size() + r.monitor.size();
      double match_wait_s = 10.0;
      if (const char* w = std::getenv("CONTINUUM_MISSION_MATCH_WAIT_S"))
        match_wait_s = std::atof(w);
      // Secured, also every handshake settled: a reader count can still hold a
      // reader of a participant that renewed, while the pair with its
      // successor never authenticates (docs/security.md).
      const double stall_s = cfg_.security.renew_after_s;
      auto pending = [&r](double after_s) {
        return r.pki.empty() ? std::vector<continuum::Handshakes::Stalled>{}
                             : r.participant->stalled_handshakes(after_s);
      };
      for (int attempt = 1;; ++attempt) {
        const auto match_deadline =
            cl::Clock::now() + std::chrono::duration_cast<cl::Clock::duration>(
                                   std::chrono::duration<double>(match_wait_s));
        // Pumping, not sleeping: a child blocked on a full stdout/stderr pipe
        // sends nothing, and once its peers' leases expire on their side only,
        // Fast DDS 2.9.1 never authenticates it again (docs/security.md).
        std::vector<continuum::Handshakes::Stalled> stalled;
        while (cl::Clock::now() < match_deadline) {
          if (static_cast<std::size_t>(r.writer->matched()) >= expected && pending(0.0).empty())
            break;
          if (stall_s > 0.0 && !(stalled = pending(stall_s)).empty()) break;
          if (!pump_before_flight(r, std::chrono::milliseconds(10))) return;
        }
        const auto matched = static_cast<std::size_t>(r.writer->matched());
        // Secured, a reader missing is a pair that may never authenticate:
        // a new participant of ours is authenticated afresh. Nothing was
        // written yet, so nobody gets the command twice.
        if ((matched >= expected && pending(0.0).empty()) || r.pki.empty() || attempt > 3) break;
        if (!stalled.empty())
          say("the DDS Security handshake with " + continuum::describe(stalled) +
              " never completed: a new launcher participant (Fast DDS 2.9.1 can leave a "
              "secured pair unauthenticated for good, docs/security.md)");
        else
          say("the MissionCommand reached " + std::to_string(matched) + " of " +
              std::to_string(expected) + " readers after " + fmt_s(match_wait_s) +
              " s: a new launcher participant (Fast DDS 2.9.1 can leave a secured pair "
              "unauthenticated for good, docs/security.md)");
        r.writer.reset();
        r.participant.reset();
        r.participant =
            std::make_unique<cdds::Participant>(domain, "continuum-launch", operator_dir(r.pki));
        r.writer = std::make_unique<MissionWriter>(*r.participant, cdds::topics::mission(),
                                                   cdds::Qos::kLatched);
      }
      if (opt_.time_mode == continuum::TimeMode::kRealtime)
        for (const auto& a : cfg_.agents)
          r.state_readers.push_back(std::make_unique<StateReader>(
              *r.participant, cdds::topics::state(a.id), cdds::Qos::kLossless,
              [&modes = r.modes, id = a.id](const continuum::msg::AgentState& s) {
                std::lock_guard<std::mutex> lock(modes.mutex);
                modes.mode[id] = static_cast<continuum::FlightMode>(s.mode());
              }));
      r.cmd = mission_command(cfg_, r.result.takeoff_time_s, r.result.mission_start_time_s);
      if (!r.writer->write(r.cmd)) r.failure = "Fast DDS refused the MissionCommand";
    } catch (const cdds::DdsError& e) {
      r.failure = std::string("DDS: ") + e.what();
    }
    if (r.failure.empty())
      say("domain " + std::to_string(domain) + ", " + std::to_string(r.agents.size()) +
          " agents; take-off at " + fmt_s(r.result.takeoff_time_s) + " s, mission start at " +
          fmt_s(r.result.mission_start_time_s) + " s (sim time)");
  }
}

// The flight, until the monitor exits, a process fails, the timeout or a signal.
void Launcher::supervise(Run& r) {
  // The flight: it ends when the monitor exits; the sim ending first is a failure.
  cl::Child* culprit = nullptr;
  std::optional<cl::Clock::time_point> landing_since;
  if (r.ended_early) {
    // Reported above; the teardown below stops what is left.
  } else if (r.failure.empty()) {
    for (;;) {
      const auto now = cl::Clock::now();
      if (now >= r.deadline) {
        r.outcome = cl::Outcome::kTimeout;
        say("timed out after " + fmt_s(opt_.timeout_s) + " s (wall clock); tearing the team down");
        break;
      }
      // Landing after a Ctrl-C: look at the team's modes five times a second.
      const cl::Clock::duration tick = landing_since
                                           ? cl::Clock::duration(std::chrono::milliseconds(200))
                                           : cl::Clock::duration(std::chrono::seconds(1));
      auto ev = team_.step(std::min<cl::Clock::duration>(r.deadline - now, tick), &signals_);
      if (std::any_of(ev.signals.begin(), ev.signals.end(), is_interrupt)) {
        r.outcome = cl::Outcome::kInterrupted;
        // Real time: vehicles in the air must come down before anything
        // stops, so the first Ctrl-C sends land_now and waits for the team
        // to be on the ground (bounded). A second one, or lockstep, stops now.
        if (opt_.time_mode == continuum::TimeMode::kLockstep || landing_since || !r.writer) {
          interrupted_ = true;
          break;
        }
        r.cmd.seq(r.cmd.seq() + 1);
        r.cmd.land_now(true);
        r.writer->write(r.cmd);
        landing_since = cl::Clock::now();
        say("interrupted: landing the team (land_now), then stopping; interrupt again to stop at "
            "once");
      }
      if (landing_since) {
        std::vector<int> ids;
        for (const auto& a : cfg_.agents) ids.push_back(a.id);
        // From the flight altitude at the landing speed, the descent's soft
        // start, the land detector, and as much again for margin.
        const double land_s =
            2.0 * (continuum::max_start_height_m(cfg_) / cfg_.control.land_speed_m_s + 0.5 +
                   cfg_.control.land_detect_s);
        const bool timed_out =
            cl::Clock::now() - *landing_since > std::chrono::duration<double>(land_s);
        if (r.modes.all_down(ids) || timed_out) {
          say(timed_out ? "the team did not report landed within " + fmt_s(land_s) + " s; stopping"
                        : "the team is down; stopping");
          interrupted_ = true;
          break;
        }
      }
      for (cl::Child* c : ev.exited) {
        if (c == r.monitor.front()) continue;
        // A dead agent is a vehicle down, not the end of the flight: the
        // simulator stops its motors, the others fly on under their failsafes
        // and the monitor judges what happens. Anything else ending is.
        if (std::find(r.agents.begin(), r.agents.end(), c) != r.agents.end()) {
          r.dead_agents.push_back(c);
          say(c->name() + " " + c->status().describe() + "; the rest of the team flies on");
        } else if (!culprit) {
          culprit = c;
        }
      }
      if (culprit) {
        r.outcome = cl::Outcome::kChildFailed;
        say(culprit->name() + " " + culprit->status().describe() + "; tearing the team down");
        if (!r.sim.empty() && culprit == r.sim.front()) {
          // The agents detect a dead simulator (SimulatorHealth), enter
          // failsafe and exit saying so: give them that long before SIGTERM.
          const double wait_s =
              continuum::health_limits(cfg_.faults, opt_.time_mode).sim_loss_exit_s;
          team_.wait_all(r.agents,
                         cl::Clock::now() + std::chrono::duration_cast<cl::Clock::duration>(
                                                std::chrono::duration<double>(wait_s)),
                         &signals_, [this](int sig) {
                           if (is_interrupt(sig)) interrupted_ = true;
                           return is_interrupt(sig);
                         });
        }
        break;
      }
      if (std::find(ev.exited.begin(), ev.exited.end(), r.monitor.front()) != ev.exited.end()) {
        r.outcome = cl::Outcome::kFlightEnded;
        break;
      }
    }
  } else {
    r.outcome = cl::Outcome::kSpawnFailed;
    say(r.failure + "; tearing the team down");
  }
}

// Stops what is left, gathers the results and decides the exit status.
int Launcher::tear_down(Run& r, const std::string& bin_dir) {
  // Teardown. The sim goes before the agents: it would report an agent that
  // stops answering as a failure.
  // Our participant goes before the team's: Fast DDS 2.9.1 aborts a process
  // now and then (PDP.cpp:1140, a remote participant's lease timer firing on
  // a proxy being removed) when many remote participants leave at once, and
  // this one has nothing left to do.
  auto leave_dds = [&r] {
    r.state_readers.clear();
    r.writer.reset();
    r.participant.reset();
  };
  if (interrupted_) {
    say("interrupted; stopping every process (SIGINT)");
    leave_dds();
    std::vector<cl::Child*> all;
    for (auto& c : team_.children()) all.push_back(c.get());
    stop(all, SIGINT);
  } else {
    stop(r.monitor, SIGTERM);  // a monitor still running writes the summary so far
    leave_dds();
    stop(r.sim, SIGTERM);
    stop(r.agents, SIGTERM);
    // Last, so nobody loses discovery while stopping; SIGTERM would kill it
    // without its own shutdown (exit 143), SIGINT ends it with 0.
    stop(r.discovery, SIGINT);
  }

  std::string err;
  r.result.sim = cl::read_json_file(r.files.sim_stats, &err);
  if (r.result.sim.is_null() && !r.sim.empty()) say("no simulator stats: " + err);
  r.result.monitor = cl::read_json_file(r.files.monitor_json, &err);
  if (r.result.monitor.is_null() && !r.monitor.empty()) say("no monitor summary: " + err);

  cl::RunEnd end;
  end.agent_died = !r.dead_agents.empty();
  if (!interrupted_ && r.outcome == cl::Outcome::kFlightEnded) {
    const auto& ms = r.monitor.front()->status();
    end.monitor_code = cl::exit_code_from_monitor(ms);
    if (end.monitor_code == cl::kExitFailure) say("monitor " + ms.describe());
    // The contract: sim and agents exit 0 on SIGTERM; anything else is a fault.
    std::vector<cl::Child*> rest = r.sim;
    rest.insert(rest.end(), r.agents.begin(), r.agents.end());
    rest.insert(rest.end(), r.discovery.begin(), r.discovery.end());
    for (auto* c : rest)
      if (!c->status().success() &&
          std::find(r.dead_agents.begin(), r.dead_agents.end(), c) == r.dead_agents.end()) {
        say(c->name() + " " + c->status().describe() + " at shutdown");
        end.others_clean = false;
      }
  }
  if (!r.dead_agents.empty() && !interrupted_) {
    // Named once more at the end, where a reader of the log looks first.
    for (auto* c : r.dead_agents)
      say(c->name() + " " + c->status().describe() + " during the flight");
    if (r.outcome == cl::Outcome::kFlightEnded) r.outcome = cl::Outcome::kAgentFailed;
  }
  end.outcome = r.outcome;
  if (!opt_.plot_dir.empty() && !interrupted_) end.plot_failed = plot(bin_dir, r.files.log) != 0;
  end.interrupted = interrupted_;
  const int code = cl::exit_status(end);
  r.result.outcome = cl::to_string(r.outcome);

  for (auto& c : team_.children()) {
    r.result.processes.emplace_back(c->name(), c->status().describe());
    r.result.usage.emplace_back(c->name(), c->usage());
  }
  r.result.exit_status = code;
  if (opt_.json) {
    std::cout << cl::result_json(r.result).dump(2) << std::endl;
  } else {
    std::string how;
    for (const auto& [name, desc] : r.result.processes)
      how += (how.empty() ? "" : "; ") + name + " " + desc;
    say("done (" + r.result.outcome + ", exit " + std::to_string(code) + "): " + how);
  }
  return code;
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
    std::cerr << "continuum-launch: " << e.what() << "\n";
    return cl::kExitFailure;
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

  // Secured: the team's PKI, from --pki or the config, else made for the run
  // (next to the compose file with --emit-compose, where the containers mount it).
  cl::Options secured = *opt;
  secured.secure = opt->secure || cfg.security.enabled;
  if (!opt->pki.empty() && !secured.secure) {
    std::cerr << "continuum-launch: --pki " << opt->pki
              << " without --secure (or security.enabled in the config)\n";
    return cl::kExitBadInput;
  }
  if (secured.secure && opt->discovery_server) {
    std::cerr << "continuum-launch: security.enabled and --discovery-server do not go together "
                 "with Fast DDS 2.9 (no secure discovery server before 2.10; docs/security.md)\n";
    return cl::kExitBadInput;
  }
  if (secured.secure && secured.pki.empty()) secured.pki = cfg.security.pki;
  std::optional<cl::TempDir> run_pki;
  if (secured.secure && secured.pki.empty()) {
    try {
      if (!opt->emit_compose.empty()) {
        secured.pki = fs::absolute(opt->emit_compose).string() + ".pki";
        std::error_code ec;
        if (!fs::exists(secured.pki, ec)) continuum::pki::create_pki(cfg, {secured.pki, false, {}});
      } else {
        run_pki.emplace("continuum-pki");
        secured.pki = run_pki->path() + "/pki";
        continuum::pki::create_pki(cfg, {secured.pki, false, {}});
      }
    } catch (const std::exception& e) {
      std::cerr << "continuum-launch: PKI: " << e.what() << "\n";
      return cl::kExitFailure;
    }
  }
  if (secured.secure) secured.pki = fs::absolute(secured.pki).string();
  opt = secured;

  if (!opt->emit_compose.empty()) {
    std::ofstream out(opt->emit_compose);
    out << cl::compose_yaml(*opt, cfg);
    out.close();
    if (!out) {
      std::cerr << "continuum-launch: cannot write " << opt->emit_compose << "\n";
      return cl::kExitBadInput;
    }
    std::cerr << "continuum-launch: wrote " << opt->emit_compose << " (" << cfg.agents.size()
              << " agents); run it with docker-compose -f " << opt->emit_compose
              << " up --exit-code-from monitor\n";
    return 0;
  }

  const std::string bin_dir = opt->bin_dir.empty() ? cl::self_dir() : opt->bin_dir;
  for (const char* name : {"continuum-sim", "continuum-agent", "continuum-monitor"}) {
    if (opt->mission_only) break;
    const fs::path p = fs::path(bin_dir) / name;
    if (::access(p.c_str(), X_OK) != 0) {
      std::cerr << "continuum-launch: " << p.string() << ": " << std::strerror(errno)
                << " (use --bin-dir)\n";
      return cl::kExitBadInput;
    }
  }
  std::error_code ec;
  const std::string profile_arg =
      opt->dds_profile.empty() ? cl::default_dds_profile() : opt->dds_profile;
  const fs::path profile = fs::absolute(profile_arg, ec);
  if (ec || !fs::is_regular_file(profile, ec) || ::access(profile.c_str(), R_OK) != 0) {
    std::cerr << "continuum-launch: DDS profile " << profile_arg << " is not a readable file"
              << (opt->dds_profile.empty() ? " (set CONTINUUM_CONFIG_DIR or --dds-profile)" : "")
              << "\n";
    return cl::kExitBadInput;
  }
  // Our own participant reads it too.
  ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", profile.c_str(), 1);
  // Every identity of the team, before anything starts: a bad file is a reason
  // here (exit 2), not a child that dies with Fast DDS's "initialization error".
  auto check_pki = [&](int domain) {
    if (!opt->secure) return std::string();
    std::vector<std::string> ids{cdds::kOperatorIdentity};
    if (!opt->mission_only) {
      ids.insert(ids.end(), {cdds::kSimIdentity, cdds::kMonitorIdentity});
      for (const auto& a : cfg.agents) ids.push_back(cdds::agent_identity(a.id));
    }
    for (const auto& id : ids)
      if (std::string err =
              cdds::check_identity_dir((fs::path(opt->pki) / id).string(), domain, id);
          !err.empty())
        return "DDS Security: " + err;
    return std::string();
  };
  if (opt->mission_only) {
    if (const std::string err = check_pki(opt->domain.value_or(0)); !err.empty()) {
      std::cerr << "continuum-launch: " << err << "\n";
      return cl::kExitBadInput;
    }
    return mission_only(*opt, cfg, *signals);
  }

  cl::Deployment dep;
  if (!opt->netns.empty()) {
    dep.ip_exe = cl::find_executable("ip", "/usr/sbin");
    if (dep.ip_exe.empty()) dep.ip_exe = cl::find_executable("ip", "/sbin");
    if (dep.ip_exe.empty()) {
      std::cerr << "continuum-launch: --netns needs ip(8) (Debian package iproute2)\n";
      return cl::kExitBadInput;
    }
    for (const auto& role : cl::netns_roles(*opt, cfg)) {
      const std::string name = cl::netns_name(opt->netns, role);
      if (!fs::exists(cl::netns_path(name), ec)) {
        std::cerr << "continuum-launch: --netns " << opt->netns << ": network namespace " << name
                  << " does not exist (" << cl::netns_path(name)
                  << "); create it with ip netns add (docs/deploy.md)\n";
        return cl::kExitBadInput;
      }
    }
  }
  if (!opt->discovery_server && !secured.secure && cfg.agents.size() > kLargeTeam)
    std::cerr << "continuum-launch: " << cfg.agents.size()
              << " agents: --discovery-server discovers and flies a team this large faster than "
                 "multicast discovery (docs/deploy.md, \"A hundred processes on one host\")\n";
  if (opt->discovery_server) {
    dep.discovery_exe = cl::find_discovery_server();
    if (dep.discovery_exe.empty()) {
      std::cerr << "continuum-launch: --discovery-server needs fast-discovery-server (Debian "
                   "package fastdds-tools) on PATH\n";
      return cl::kExitBadInput;
    }
    std::error_code ec;
    if (const std::string p = cl::default_config_dir() + "/dds_discovery_server.xml";
        fs::is_regular_file(p, ec))
      dep.discovery_profile = p;
    const std::string ns =
        opt->netns.empty() ? "" : cl::netns_path(cl::netns_name(opt->netns, "discovery"));
    std::string err;
    if (!cl::probe_discovery_endpoint(ns, dep.discovery_address, dep.discovery_port, &err)) {
      std::cerr << "continuum-launch: discovery server: " << err << "\n";
      return cl::kExitBadInput;
    }
    ::setenv("ROS_DISCOVERY_SERVER", cl::discovery_env(dep).c_str(), 1);
  }
  if (!opt->netns.empty()) {
    // Before any thread: every thread Fast DDS makes inherits it.
    if (const std::string err =
            cl::enter_netns(cl::netns_path(cl::netns_name(opt->netns, "launch")));
        !err.empty()) {
      std::cerr << "continuum-launch: --netns: " << err << "\n";
      return cl::kExitBadInput;
    }
  }

  std::optional<cl::DomainLock> lock;
  const std::string lock_dir = cl::domain_lock_dir();
  // The simulator, the agents, the monitor and this launcher share the host
  // (in --netns every namespace is a host of its own, but the bound is cheap).
  const int participants = static_cast<int>(cfg.agents.size()) + 3;
  const int last_domain = std::min(cl::DomainLock::kLastAuto, cdds::max_domain_for(participants));
  if (last_domain < cl::DomainLock::kFirstAuto) {
    std::cerr << "continuum-launch: " << participants
              << " DDS participants on one host exceed the RTPS port range on every domain\n";
    return cl::kExitBadInput;
  }
  if (opt->domain && *opt->domain > last_domain) {
    std::cerr << "continuum-launch: on domain " << *opt->domain << " the team's " << participants
              << " DDS participants (simulator, agents, monitor, launcher) would need ports up to "
              << cdds::highest_port(*opt->domain, participants - 1)
              << ", beyond 65535: choose a domain of at most " << last_domain << "\n";
    return cl::kExitBadInput;
  }
  try {
    if (opt->domain) {
      lock = cl::DomainLock::try_acquire(*opt->domain, lock_dir);
      if (!lock) {
        std::cerr << "continuum-launch: domain " << *opt->domain
                  << " is in use by another continuum-launch (" << lock_dir << "/" << *opt->domain
                  << ".lock is locked); choose another or omit --domain\n";
        return cl::kExitBadInput;
      }
    } else {
      lock = cl::DomainLock::acquire_any(static_cast<std::uint64_t>(::getpid()), lock_dir,
                                         cl::DomainLock::kFirstAuto, last_domain);
      if (!lock) {
        std::cerr << "continuum-launch: every DDS domain in [" << cl::DomainLock::kFirstAuto << ", "
                  << last_domain << "] is locked by another launcher\n";
        return cl::kExitFailure;
      }
    }
  } catch (const std::runtime_error& e) {
    std::cerr << "continuum-launch: " << e.what() << "\n";
    return cl::kExitFailure;
  }

  if (const std::string err = check_pki(lock->id()); !err.empty()) {
    std::cerr << "continuum-launch: " << err << "\n";
    return cl::kExitBadInput;
  }
  dep.pki = opt->secure ? opt->pki : std::string();
  try {
    Launcher launcher(*opt, std::move(cfg), *signals);
    return launcher.run(lock->id(), bin_dir, profile.string(), dep);
  } catch (const std::exception& e) {
    std::cerr << "continuum-launch: " << e.what() << "\n";
    return cl::kExitFailure;
  }
}
