// One launched run of a team (team_run.cpp: the start; team_flight.cpp: the
// flight and the end): spawn the simulator, the agents and the monitor,
// wait for them to match (StartupWatch), send the MissionCommand
// (MissionSender), supervise the flight until the monitor's verdict, tear
// everything down and report. The rules it follows are library classes
// (StartupWatch, MissionWait, exit_status, landing_timeout_s); this class
// spawns, pumps, signals and logs.
//
// Reads: continuum/state/<id> (AgentState, lossless) of every agent, real
// time only, to wait for the team to land after a Ctrl-C;
// continuum/sim/fault_notice (FaultInjector).
// Writes: continuum/mission (MissionCommand, latched) through MissionSender;
// continuum/launch/evidence (FaultInjector): the faults it acted on and the
// agents it saw end.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "continuum/config.hpp"
#include "fault_injector.hpp"
#include "launcher.hpp"
#include "mission_sender.hpp"
#include "process.hpp"
#include "startup.hpp"

namespace continuum::launch {

class Launcher {
 public:
  Launcher(const Options& opt, TeamConfig cfg, SignalWatch& signals);
  /// out_fd / err_fd: where the children's stdout and stderr lines and the
  /// launcher's own lines go (Team).
  Launcher(const Options& opt, TeamConfig cfg, SignalWatch& signals, int out_fd, int err_fd);

  /// The whole run on `domain` (locked by the caller); the launcher's exit status.
  int run(int domain, const std::string& bin_dir, const std::string& dds_profile,
          const Deployment& dep);
  /// What --json prints, once run() has returned.
  const RunResult& result() const { return result_; }

 private:
  using StateReader = dds::Reader<msg::AgentState, msg::AgentStatePubSubType>;
  void say(const std::string& s) { team_.say("continuum-launch: " + s); }
  // Stops `which` with sig; a further Ctrl-C cuts the grace short.
  void stop(const std::vector<Child*>& which, int sig);
  void report_kills(const std::vector<Child*>& which, int sig);
  int plot(const std::string& bin_dir, const std::string& log);

  // What the steps of run() share.
  struct Run {
    explicit Run(const StartupWaits& w) : waits(w), watch(w.startup_timeout_s, w.restarts) {}
    TempDir tmp;
    RunFiles files;
    RunResult result;
    Outcome outcome = Outcome::kSpawnFailed;
    Clock::time_point deadline;
    Clock::time_point started;  ///< the first spawn
    StartupWaits waits;
    StartupWatch watch;
    double elapsed_s() const {
      return std::chrono::duration<double>(Clock::now() - started).count();
    }
    std::vector<Child*> sim, agents, monitor, discovery;
    std::string failure;  ///< why the team could not start or get its mission
    bool ended_early = false;
    // Our own participant: it carries the MissionCommand for the whole run.
    std::unique_ptr<MissionSender> sender;
    std::mutex modes_mutex;
    std::map<int, FlightMode> modes;  ///< every agent's latest flight mode (real time)
    std::vector<std::unique_ptr<StateReader>> state_readers;
    msg::MissionCommand cmd;
    std::vector<Child*> dead_agents;
    /// On the sender's participant, from just before the mission goes out.
    std::unique_ptr<FaultInjector> injector;
    std::size_t faults_handled = 0;      ///< of opt_.faults, announced and acted on
    std::vector<Child*> stopped_agents;  ///< SIGSTOPped by a stop fault
    std::string pki;                     ///< secured: the team's PKI (the launcher is its operator)
    std::vector<SpawnOptions> commands;  ///< what spawn() started, in order
  };
  void spawn(Run& r, int domain, const std::string& bin_dir, const std::string& dds_profile,
             const Deployment& dep);
  void wait_until_ready(Run& r);
  void send_mission(Run& r, int domain);
  /// Pumps the children's output for `timeout`; false (and the run ended
  /// early) when a child exited or an interrupt came before the flight.
  /// `finish`: say the startup's last line first.
  bool pump_before_flight(Run& r, Clock::duration timeout, bool finish = false);
  StartupState startup_state(const Run& r) const;
  /// Restarts agent `id` (0: the monitor) with the command it was started with.
  void restart(Run& r, int id);
  void supervise(Run& r);
  /// Acts on the faults the simulator announced (kill and reap, stop,
  /// sim-kill) and says so to it; children reaped meanwhile go into ev.
  void act_on_faults(Run& r, Team::Events& ev);
  /// Agent id of one of r.agents; 0 for any other child.
  int agent_id(const Run& r, const Child* c) const;
  /// After the first Ctrl-C in real time: true once the team is down or
  /// landing_timeout_s() has passed since `since` (said either way).
  bool landed(Run& r, Clock::time_point since);
  int tear_down(Run& r, const std::string& bin_dir);

  const Options& opt_;
  TeamConfig cfg_;
  SignalWatch& signals_;
  Team team_;
  Clock::duration grace_;
  bool interrupted_ = false;
  RunResult result_;
};

/// The operator's identity directory in `pki` (empty: unsecured), the only
/// identity allowed to publish the MissionCommand.
std::string operator_dir(const std::string& pki);
/// SIGINT, SIGTERM and SIGHUP: the signals that stop a run.
bool is_interrupt(int sig);
/// `v` with three decimals, as the launcher's lines print seconds.
std::string fmt_s(double v);

}  // namespace continuum::launch
