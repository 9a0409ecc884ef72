// The flight and the end of a launched run (Launcher, team_run.hpp): the
// supervision until the monitor's verdict, the landing after a Ctrl-C in
// real time, the teardown, the result and the plot.
#include <unistd.h>

#include <algorithm>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <optional>

#include "continuum/fault_schedule.hpp"
#include "continuum/peer_health.hpp"
#include "team_run.hpp"

namespace continuum::launch {

namespace fs = std::filesystem;

namespace {

// continuum-plot draws a few PNGs from a CSV; this is far more than it needs.
constexpr auto kPlotTimeout = std::chrono::seconds(300);

}  // namespace

int Launcher::plot(const std::string& bin_dir, const std::string& log) {
  const std::string exe = find_executable("continuum-plot", bin_dir);
  if (exe.empty()) {
    say("continuum-plot is not installed (not in " + bin_dir + " nor on PATH); skipping --plot");
    return 0;
  }
  std::error_code ec;
  if (!fs::exists(log, ec)) {
    say("no log " + log + " to plot; skipping --plot");
    return 0;
  }
  Child* p = nullptr;
  try {
    p = &team_.spawn({"plot", {exe, log, "-o", opt_.plot_dir}, {}});
  } catch (const SpawnError& e) {
    say(e.what());
    return kExitFailure;
  }
  team_.wait_all({p}, Clock::now() + kPlotTimeout, &signals_, [this](int s) {
    if (is_interrupt(s)) interrupted_ = true;
    return is_interrupt(s);
  });
  if (!p->status().success()) {
    say("plot " + p->status().describe());
    return kExitFailure;
  }
  say("figures in " + opt_.plot_dir);
  return 0;
}

bool Launcher::landed(Run& r, Clock::time_point since) {
  std::vector<int> ids;
  for (const auto& a : cfg_.agents) ids.push_back(a.id);
  const double land_s = landing_timeout_s(cfg_);
  const bool timed_out = Clock::now() - since > std::chrono::duration<double>(land_s);
  bool down = false;
  {
    std::lock_guard<std::mutex> lock(r.modes_mutex);
    down = all_down(r.modes, ids);
  }
  if (!down && !timed_out) return false;
  say(timed_out ? "the team did not report landed within " + fmt_s(land_s) + " s; stopping"
                : "the team is down; stopping");
  return true;
}

int Launcher::agent_id(const Run& r, const Child* c) const {
  // r.agents is in config order (team_commands), also after a restart.
  for (std::size_t i = 0; i < r.agents.size() && i < cfg_.agents.size(); ++i)
    if (r.agents[i] == c) return cfg_.agents[i].id;
  return 0;
}

void Launcher::act_on_faults(Run& r, Team::Events& ev) {
  for (const FaultInjector::Due& d : r.injector->take_due()) {
    ++r.faults_handled;
    const Fault& f = d.fault;
    Child* agent = nullptr;
    for (std::size_t i = 0; i < r.agents.size() && i < cfg_.agents.size(); ++i)
      if (cfg_.agents[i].id == f.agent) agent = r.agents[i];
    const std::string what = std::string("fault ") + to_string(f.kind) +
                             (f.agent ? " of agent " + std::to_string(f.agent) : "") +
                             " at t = " + fmt_s(d.time_s) + " s (tick " + std::to_string(d.tick) +
                             ", simulated)";
    switch (f.kind) {
      case FaultKind::kKill:
        say(what + ": SIGKILL");
        if (agent && agent->running()) {
          agent->signal(SIGKILL);
          // Reaped before the simulator hears of it: the vehicle is lost at
          // this very tick. SIGKILL cannot be refused; the bound is for a
          // process stuck in the kernel.
          const auto until = Clock::now() + std::chrono::seconds(5);
          while (agent->running() && Clock::now() < until) {
            Team::Events more = team_.step(std::chrono::milliseconds(10), &signals_);
            ev.exited.insert(ev.exited.end(), more.exited.begin(), more.exited.end());
            ev.signals.insert(ev.signals.end(), more.signals.begin(), more.signals.end());
          }
        }
        if (agent && !agent->running()) r.injector->exited(f.agent);
        break;
      case FaultKind::kStop:
        say(what + ": SIGSTOP");
        if (agent && agent->running() && agent->signal(SIGSTOP)) {
          r.stopped_agents.push_back(agent);
          r.injector->stopped(f.agent);
        }
        break;
      case FaultKind::kSimKill:
        say(what + ": SIGKILL to the simulator");
        if (!r.sim.empty()) r.sim.front()->signal(SIGKILL);
        continue;  // nobody is left to hear that it was done
      case FaultKind::kMocapLoss:
        say(what + ": the simulator drops its mocap from now on");
        break;
      case FaultKind::kLinkCut:
        say(what + ": the agent writes no more states");
        break;
    }
    r.injector->acted(d.seq);
  }
}

// The flight, until the monitor exits, a process fails, the timeout or a signal.
void Launcher::supervise(Run& r) {
  // The flight: it ends when the monitor exits; the sim ending first is a failure.
  Child* culprit = nullptr;
  std::optional<Clock::time_point> landing_since;
  if (r.ended_early) {
    // Reported above; the teardown below stops what is left.
  } else if (r.failure.empty()) {
    for (;;) {
      const auto now = Clock::now();
      if (now >= r.deadline) {
        r.outcome = Outcome::kTimeout;
        say("timed out after " + fmt_s(opt_.timeout_s) + " s (wall clock); tearing the team down");
        break;
      }
      // Landing after a Ctrl-C: look at the team's modes five times a second;
      // a fault still to come is looked for every 5 ms (in lockstep the
      // simulator holds its clock until it is acted on).
      const Clock::duration tick = r.injector && r.faults_handled < opt_.faults.size()
                                       ? Clock::duration(std::chrono::milliseconds(5))
                                   : landing_since ? Clock::duration(std::chrono::milliseconds(200))
                                                   : Clock::duration(std::chrono::seconds(1));
      auto ev = team_.step(std::min<Clock::duration>(r.deadline - now, tick), &signals_);
      if (r.injector) act_on_faults(r, ev);
      if (std::any_of(ev.signals.begin(), ev.signals.end(), is_interrupt)) {
        r.outcome = Outcome::kInterrupted;
        // Real time: vehicles in the air must come down before anything
        // stops, so the first Ctrl-C sends land_now and waits for the team
        // to be on the ground (bounded). A second one, or lockstep, stops now.
        if (opt_.time_mode == TimeMode::kLockstep || landing_since || !r.sender) {
          interrupted_ = true;
          break;
        }
        r.cmd.seq(r.cmd.seq() + 1);
        r.cmd.land_now(true);
        r.sender->write(r.cmd);
        landing_since = Clock::now();
        say("interrupted: landing the team (land_now), then stopping; interrupt again to stop at "
            "once");
      }
      if (landing_since && landed(r, *landing_since)) {
        interrupted_ = true;
        break;
      }
      for (Child* c : ev.exited) {
        if (c == r.monitor.front()) continue;
        // A dead agent is a vehicle down, not the end of the flight: the
        // simulator stops its motors, the others fly on under their failsafes
        // and the monitor judges what happens. Anything else ending is.
        if (std::find(r.agents.begin(), r.agents.end(), c) != r.agents.end()) {
          r.dead_agents.push_back(c);
          // Certain evidence: the simulator takes the vehicle for lost at once.
          if (r.injector) r.injector->exited(agent_id(r, c));
          say(c->name() + " " + c->status().describe() + "; the rest of the team flies on");
        } else if (!culprit) {
          culprit = c;
        }
      }
      if (culprit) {
        r.outcome = Outcome::kChildFailed;
        say(culprit->name() + " " + culprit->status().describe() + "; tearing the team down");
        if (!r.sim.empty() && culprit == r.sim.front()) {
          // The agents detect a dead simulator (SimulatorHealth), enter
          // failsafe and exit saying so: give them that long before SIGTERM.
          const double wait_s = health_limits(cfg_.faults, opt_.time_mode).sim_loss_exit_s;
          team_.wait_all(r.agents,
                         Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                            std::chrono::duration<double>(wait_s)),
                         &signals_, [this](int sig) {
                           if (is_interrupt(sig)) interrupted_ = true;
                           return is_interrupt(sig);
                         });
        }
        break;
      }
      if (std::find(ev.exited.begin(), ev.exited.end(), r.monitor.front()) != ev.exited.end()) {
        r.outcome = Outcome::kFlightEnded;
        break;
      }
    }
  } else {
    r.outcome = Outcome::kSpawnFailed;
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
    r.injector.reset();
    r.state_readers.clear();
    r.sender.reset();
  };
  if (interrupted_) {
    say("interrupted; stopping every process (SIGINT)");
    leave_dds();
    std::vector<Child*> all;
    for (auto& c : team_.children()) all.push_back(c.get());
    stop(all, SIGINT);
  } else {
    stop(r.monitor, SIGTERM);  // a monitor still running writes the summary so far
    leave_dds();
    stop(r.sim, SIGTERM);
    // A stopped agent acts on no signal but SIGKILL until it runs again.
    team_.signal(r.stopped_agents, SIGCONT);
    for (const auto& [first, last] : stop_batches(r.agents.size(), kStopBatch))
      stop({r.agents.begin() + static_cast<std::ptrdiff_t>(first),
            r.agents.begin() + static_cast<std::ptrdiff_t>(last)},
           SIGTERM);
    // Last, so nobody loses discovery while stopping; SIGTERM would kill it
    // without its own shutdown (exit 143), SIGINT ends it with 0.
    stop(r.discovery, SIGINT);
  }

  std::string err;
  r.result.sim = read_json_file(r.files.sim_stats, &err);
  if (r.result.sim.is_null() && !r.sim.empty()) say("no simulator stats: " + err);
  r.result.monitor = read_json_file(r.files.monitor_json, &err);
  r.result.lost_clearance = lost_clearance_json(cfg_, r.result.sim, r.result.mission_start_time_s);
  if (r.result.monitor.is_null() && !r.monitor.empty()) say("no monitor summary: " + err);

  RunEnd end;
  end.agent_died = !r.dead_agents.empty();
  if (!interrupted_ && r.outcome == Outcome::kFlightEnded) {
    const auto& ms = r.monitor.front()->status();
    end.monitor_code = exit_code_from_monitor(ms);
    if (end.monitor_code == kExitFailure) say("monitor " + ms.describe());
    // The contract: sim and agents exit 0 on SIGTERM; anything else is a fault.
    std::vector<Child*> rest = r.sim;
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
    if (r.outcome == Outcome::kFlightEnded) r.outcome = Outcome::kAgentFailed;
  }
  end.outcome = r.outcome;
  if (!opt_.plot_dir.empty() && !interrupted_) end.plot_failed = plot(bin_dir, r.files.log) != 0;
  end.interrupted = interrupted_;
  const int code = exit_status(end);
  r.result.outcome = to_string(r.outcome);

  for (auto& c : team_.children()) {
    r.result.processes.emplace_back(c->name(), c->status().describe());
    r.result.usage.emplace_back(c->name(), c->usage());
  }
  r.result.exit_status = code;
  result_ = r.result;
  if (!opt_.json) {
    say("done (" + r.result.outcome + ", exit " + std::to_string(code) +
        "): " + summarise_ends(r.result.processes));
  }
  return code;
}

}  // namespace continuum::launch
