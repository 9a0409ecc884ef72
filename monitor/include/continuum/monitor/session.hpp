// One monitoring run without DDS: frames in (agent states, ground truth,
// mission commands), samples assembled, evaluated, judged and logged, the
// verdict out. continuum-monitor feeds it from its DDS readers; tests feed it
// synthetic flights.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "continuum/config.hpp"
#include "continuum/monitor/assembler.hpp"
#include "continuum/monitor/csv_log.hpp"
#include "continuum/monitor/evaluator.hpp"
#include "continuum/monitor/judge.hpp"
#include "continuum/monitor/live_view.hpp"
#include "continuum/monitor/report.hpp"
#include "continuum/sample_check.hpp"
#include "continuum/stamp_clock.hpp"

namespace continuum::monitor {

/// MissionCommand without DDS.
struct MissionFrame {
  std::uint32_t seq = 0;
  double takeoff_time_s = 0.0;
  double mission_start_time_s = 0.0;
  bool land_now = false;
  std::uint64_t config_fingerprint = 0;
};

struct SessionOptions {
  PositionSource source = PositionSource::kAuto;
  double truth_wait_s = 1.0;  ///< see SampleAssembler
  std::string log_path;       ///< CSV log; empty: none (the sidecar goes next to it)
  /// Called with every sample evaluated, in time order, after the judge and
  /// the log had it (a recording's or a live view's channels); may be empty.
  std::function<void(const Sample&, const Evaluation&)> on_evaluated;
};

/// Wall time (s since the monitor started) by which a monitor given
/// `--timeout timeout_s` has exited even if a DDS call never returns (it
/// stops at timeout_s, then tears its participant down): timeout_s plus
/// kExitGrace_s. None without a timeout (timeout_s 0).
inline constexpr double kExitGrace_s = 15.0;
std::optional<double> exit_deadline_s(double timeout_s);
/// Wall time (s) the monitor waits for its participant to leave, at a
/// renewal and at its end (node::returns_within). A teardown that has not
/// returned by then is left behind: the renewal goes on with a new
/// participant; at the end the summary is written and the process exits with
/// its verdict's status. Well below kExitGrace_s, so the summary comes first.
inline constexpr double kTeardownLimit_s = 5.0;

class Session {
 public:
  /// Throws std::invalid_argument (team the monitor cannot evaluate) or
  /// std::runtime_error (log or sidecar cannot be written).
  Session(const TeamConfig& cfg, SessionOptions opt);

  /// States failing check_state are counted (rejected()) and go no further.
  /// The clock they are judged against is the newest simulated time accepted
  /// so far from any source (ground truth or a state), which jumps ahead when
  /// the team's states agree that it is behind (StampClock).
  void on_state(const StateFrame& f);
  /// The stream of samples starts again after a gap (the monitor renewed its
  /// DDS participant, docs/security.md): the next state sets the clock the
  /// others are checked against, not the last one heard before the gap, which
  /// would take every later state for one from the future.
  void on_stream_restart() { clock_.reset(); }
  void on_truth(const TruthFrame& f);
  const RejectCounts& rejected() const { return rejected_; }
  /// Agent `id`'s process died (the node decides: liveliness, or its states
  /// stopped while the rest of the team's go on, in wall time): the
  /// flight goes on being judged without its states, the flight ends when the
  /// others are done, and the verdict cannot be "held".
  void on_agent_lost(int id);
  /// Agent `id`'s state stream missed `n` DDS DEADLINEs: counted while it
  /// flies (summary faults.agents.<id>.state_deadlines_missed) and shown as
  /// "silent" in the live table until its next state.
  void on_state_deadline(int id, std::uint64_t n);
  void on_mission(const MissionFrame& f);
  /// Evaluates, judges and logs every sample completed so far. Until the
  /// mission start is known, samples wait in a backlog (so a MissionCommand
  /// that arrives after the first states still sets their plan time); past
  /// kMaxBacklog the oldest go through without a plan time.
  void process();

  /// Every agent's latest state reports mission_complete.
  bool flight_ended() const;
  /// Set when a state or the MissionCommand carries another config
  /// fingerprint than this monitor's configuration (0 counts as unknown).
  const std::optional<std::string>& bad_input() const { return bad_input_; }
  /// Samples still waiting for their ground truth or other agents.
  std::size_t pending() const { return assembler_.pending(); }

  /// Ends the run: processes the backlog, rewrites the sidecar, flushes the
  /// log, and decides. Call once.
  Verdict finish(bool interrupted, bool timed_out);

  RunInfo run_info() const;
  nlohmann::json summary_json(const Verdict& v) const;
  std::string summary_text(const Verdict& v) const;
  /// Some agent's state was accepted. The live view begins then: before it
  /// there is nothing to show, and continuum-launch, which shares the
  /// terminal, is still printing while it starts the team.
  bool states_seen() const;
  /// The live view's lines for this layout (live_view.hpp).
  std::vector<std::string> live_view(bool colour, const LiveLayout& layout) const;

  const Evaluator& evaluator() const { return ev_; }
  const Judge& judge() const { return judge_; }
  const std::optional<Evaluation>& latest() const { return latest_; }

  static constexpr std::size_t kMaxBacklog = 36000;  ///< 10 min of 60 Hz samples

 private:
  void consume(const Sample& s);

  Evaluator ev_;
  SessionOptions opt_;
  SampleAssembler assembler_;
  MissionPhase phase_;
  Judge judge_;
  std::unique_ptr<CsvLog> log_;
  std::deque<Sample> backlog_;
  std::optional<Evaluation> latest_;
  std::map<int, LiveAgent> live_;
  std::optional<std::string> bad_input_;
  std::set<int> team_ids_;
  RejectCounts rejected_;
  StampClock clock_;
  std::map<int, double> lost_at_;                 ///< agent -> the monitor's clock when it was lost
  std::optional<std::uint64_t> last_truth_tick_;  ///< of the newest ground truth
  std::set<int> down_;                            ///< its vehicles not flying
  /// Per agent, from its states: what the faults did (summary "faults").
  struct AgentFaults {
    std::uint64_t fallback_states = 0;       ///< states with using_fallback
    std::optional<double> first_fallback_s;  ///< stamp of the first
    std::optional<double> last_fallback_s;   ///< stamp of the last
    std::uint32_t mocap_gaps = 0, stale_neighbor_events = 0, link_lost = 0, rejected = 0;
    std::uint32_t deadlines_missed = 0;        ///< as the agent reports them
    std::uint64_t state_deadlines_missed = 0;  ///< its state stream's, seen by this monitor
    std::optional<double> failsafe_at_s;
    std::optional<double> land_at_s;           ///< stamp of its first state in kLand
    std::uint32_t guard_breaches = 0;          ///< as the agent reports them
    std::optional<double> guard_tripped_at_s;  ///< stamp of its first state saying so
  };
  std::map<int, AgentFaults> faults_;  ///< agent -> the monitor's clock when it was lost
  bool flight_ended_ = false;
  bool interrupted_ = false, timed_out_ = false;
};

}  // namespace continuum::monitor
