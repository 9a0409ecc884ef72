// The launcher's startup progress: how many agents are up and matched while a
// team starts, when to say so, and who is missing when it gives up. Pure (no
// processes, no clock): the launcher feeds it the state and the wall time.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "mission.hpp"
#include "process.hpp"

namespace continuum::launch {

/// Where one agent is on its way to the flight, as the launcher sees it.
enum class AgentStage {
  kNotStarted,  ///< not spawned (its spawn, or an earlier one, failed)
  kExited,      ///< its process ended before the flight
  kUp,          ///< running, its readers of the teammates' states not all matched yet
  kMatched,     ///< running, every teammate state reader matched (its --matched-file exists)
};

struct AgentStartup {
  int id = 0;
  AgentStage stage = AgentStage::kNotStarted;
  std::string exit;  ///< kExited: how it ended, ExitStatus::describe() ("exited with status 1")
  bool operator==(const AgentStartup&) const = default;
};

/// The stage of a process the launcher spawned (`c`, null if it was not) and
/// whose readiness file exists or not (`matched`).
AgentStartup startup_of(int id, const Child* c, bool matched);

/// The team at one moment of its startup.
struct StartupState {
  std::vector<AgentStartup> agents;  ///< config order
  /// kMatched once it matched every agent's state and the ground truth (its --ready-file).
  AgentStartup monitor;
  bool operator==(const StartupState&) const = default;
};

/// Every agent matched and the monitor ready: the flight can start.
bool ready(const StartupState& s);
std::size_t agents_up(const StartupState& s);  ///< kUp or kMatched
std::size_t agents_matched(const StartupState& s);

/// "37/40 agents up, 35/40 matched" and, while not ready, what is missing,
/// grouped by what each lacks, in config order within a group: "4 7 12 (not
/// matched), 19 (not started), 3 (exited with status 1), the monitor (not
/// matched)" (the monitor, not counted in `max_ids`, as any agent). At most `max_ids` ids are
/// listed (0: all); a group cut short ends in "... and K more", a group left out entirely reads "K
/// more".
std::string missing_list(const StartupState& s, std::size_t max_ids);

struct StartupProgressOptions {
  double min_interval_s = 1.0;  ///< wall time between two progress lines, at least
  double repeat_s = 10.0;       ///< an unchanged state is said again after this long
  std::size_t max_ids = 12;     ///< ids a progress line lists (the final line lists all)
};

/// When the launcher prints a progress line while the team starts, and the
/// wall times of the milestones (s since the first spawn; measured by the
/// caller's steady clock).
class StartupProgress {
 public:
  explicit StartupProgress(StartupProgressOptions opt = {}) : opt_(opt) {}

  /// Records the state at wall time t_s. Returns the line to print now: the
  /// first state; a state that differs from the last one printed once
  /// min_interval_s has passed since that line; an unchanged one after
  /// repeat_s. Never for a ready state: finish() says that.
  std::optional<std::string> update(double t_s, const StartupState& s);
  /// Records the state at wall time t_s and returns the last line: "40/40
  /// agents up, 40/40 matched, the monitor ready after 3.4 s" when ready,
  /// else the same counts and "; missing " with every missing agent listed.
  std::string finish(double t_s, const StartupState& s);

  /// The first wall time at which every agent was up / matched / the team ready.
  std::optional<double> all_up_s() const { return all_up_s_; }
  std::optional<double> all_matched_s() const { return all_matched_s_; }
  std::optional<double> ready_s() const { return ready_s_; }
  /// {"all_up_s", "all_matched_s", "ready_s"}: those times, null if not reached.
  nlohmann::json json() const;

 private:
  void record(double t_s, const StartupState& s);
  std::string line(double t_s, const StartupState& s, std::size_t max_ids,
                   const char* missing) const;

  StartupProgressOptions opt_;
  std::optional<StartupState> printed_;  ///< the state of the last line printed
  double printed_at_s_ = 0.0;
  std::optional<double> all_up_s_, all_matched_s_, ready_s_;
};

/// When a secured team's startup restarts a process whose readers stay
/// unmatched: Fast DDS 2.9.1 can leave a pair of secured participants that
/// discovered each other unauthenticated for good (docs/security.md), and a
/// new participant is authenticated afresh by everyone.
struct StuckRestartOptions {
  double after_s = 10.0;  ///< wall time since its (re)start with its readers still unmatched
  int max_restarts = 3;   ///< per process; 0: never restarted
};

/// Which agents (by id) and the monitor (id 0) to restart. Pure: the launcher
/// feeds it the startup state and the wall time (s since the first spawn).
class StuckRestarts {
 public:
  explicit StuckRestarts(StuckRestartOptions opt = {}) : opt_(opt) {}
  /// Processes that are up, unmatched, started more than after_s ago and have
  /// restarts left, in config order, the monitor last. Each is taken as
  /// restarted at t_s (its clock starts again).
  std::vector<int> due(double t_s, const StartupState& s);
  int restarts(int id) const;
  int total() const;  ///< restarts of every process so far
  const StuckRestartOptions& options() const { return opt_; }

 private:
  struct Process {
    int id;
    double since_s;  ///< (re)started, or first seen up
    int restarts;
  };
  Process& of(int id, double t_s);

  StuckRestartOptions opt_;
  std::vector<Process> p_;
};

/// The launcher's waits and retry counts between the first spawn and the
/// MissionCommand (docs/launch.md, "Waiting for the team"), wall times in s;
/// startup_waits() (launcher.hpp) derives them from the command line and the config.
struct StartupWaits {
  /// From the first spawn until every agent has matched and the monitor is
  /// ready (--startup-timeout; default default_startup_timeout_s()).
  double startup_timeout_s = 60.0;
  /// Restarting a process that stays unmatched (after_s 10 s, at most 3
  /// restarts each); unsecured runs set max_restarts 0.
  StuckRestartOptions restarts;
  /// Waiting for the team's readers of the MissionCommand: match_wait_s 10 s
  /// (--mission-match-wait); secured, renewing the launcher's participant when
  /// a handshake stalls (stall_s = security.renew_after_s), at most 3 times;
  /// unsecured runs set max_renewals 0.
  MissionWaitOptions mission;
};

/// The launcher's startup, from the first spawn to a team ready for its
/// MissionCommand: the progress line to print, the processes to restart,
/// and when to give up. Pure: fed the startup state and the wall time (s
/// since the first spawn, the caller's steady clock).
class StartupWatch {
 public:
  enum class Verdict {
    kWaiting,   ///< look again
    kReady,     ///< every agent matched, the monitor ready
    kTimedOut,  ///< not ready more than timeout_s after the first spawn
  };
  struct Step {
    Verdict verdict = Verdict::kWaiting;
    std::optional<std::string> line;  ///< the line to print now, if any
    std::vector<int> restart;         ///< restart now: agents by id, the monitor as 0
  };

  StartupWatch(double timeout_s, StuckRestartOptions restarts, StartupProgressOptions progress = {})
      : timeout_s_(timeout_s), progress_(progress), restarts_(restarts) {}

  /// At wall time t_s: ready (with StartupProgress::finish()'s line), timed
  /// out (with the line naming every missing process), or waiting (with
  /// StartupProgress::update()'s line, if due, and StuckRestarts::due()).
  Step look(double t_s, const StartupState& s);
  /// While the team is being spawned: StartupProgress::update()'s line, if due.
  std::optional<std::string> spawning(double t_s, const StartupState& s) {
    return progress_.update(t_s, s);
  }
  /// The last line when the launcher stops waiting for another reason (a
  /// process ended, an interrupt, a spawn that failed).
  std::string finish(double t_s, const StartupState& s) { return progress_.finish(t_s, s); }

  double timeout_s() const { return timeout_s_; }
  const StuckRestarts& restarts() const { return restarts_; }
  /// StartupProgress::json() and "restarts": every restart so far.
  nlohmann::json json() const;

 private:
  double timeout_s_;
  StartupProgress progress_;
  StuckRestarts restarts_;
};

/// How many agents the launcher stops at once at the end of a flight. Fast
/// DDS 2.9.1 aborts a participant now and then (PDP.cpp:1140, a remote
/// participant's lease check running on a proxy being removed) when many of
/// its remote participants leave at the same moment; a team stopped a few at
/// a time, each batch gone before the next is told, leaves each survivor
/// only a few proxies to remove at once.
inline constexpr std::size_t kStopBatch = 10;

/// The [first, last) index ranges, in order, of `n` processes stopped
/// `batch` at a time (batch 0: all at once); none for n = 0.
std::vector<std::pair<std::size_t, std::size_t>> stop_batches(std::size_t n, std::size_t batch);

}  // namespace continuum::launch
