// Peer health: when a process takes a teammate (an agent, the simulator) for
// stalled or dead. The rules of docs/reliability.md's failsafe table, fed
// events (token lost / regained, sample seen, deadline missed) with their
// times by the nodes, which only wire DDS to these classes. Times are seconds
// on one clock per instance: the wall clock for liveliness and answers,
// simulated time where a rule says so.
#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "continuum/fault_params.hpp"
#include "continuum/time_mode.hpp"

namespace continuum {

/// Wall time (s) a lockstep follower waits for its in-neighbours' states of a
/// tick before it flies on what is there (continuum-agent).
inline constexpr double kNeighborWait_s = 2.0;

/// Every silence limit of the failsafes, derived here only from the lease and
/// the neighbour wait, so that their order holds for any valid lease.
struct HealthLimits {
  double lease_s = 0.0;  ///< faults.liveliness_lease (wall)
  /// A lost token must stay lost this long before its process is taken for
  /// dead (confirm_loss_s): three leases in lockstep, 0 in real time.
  double confirm_s = 0.0;
  /// The simulator takes an agent that has not answered for this long for
  /// hung, token or not: 8 leases, and at least twice the neighbour wait (a
  /// live follower may wait that long for a dead in-neighbour).
  double agent_hung_s = 0.0;
  /// An agent takes the simulator for lost after this long without a frame,
  /// token or not (4 leases).
  double sim_silent_s = 0.0;
  /// The launcher gives the agents this long to exit after the simulator died
  /// (sim_silent_s and 1.5 s to enter the failsafe and exit).
  double sim_loss_exit_s = 0.0;
  /// The monitor takes an agent for lost when no state came from it for this
  /// long (wall, the neighbour wait) while a teammate's states went on for
  /// monitor_lag_s of simulated time past its last one.
  double monitor_silent_s = 0.0;
  double monitor_lag_s = 1.0;
};

/// The limits for this faults section, time mode and neighbour wait.
HealthLimits health_limits(const FaultParams& f, TimeMode mode,
                           double neighbor_wait_s = kNeighborWait_s);

/// One process's liveliness token as a watcher sees it: suspect from the
/// moment it is reported lost, dead once that has lasted confirm_s.
class TokenHealth {
 public:
  TokenHealth() = default;
  explicit TokenHealth(double confirm_s) : confirm_s_(confirm_s) {}
  /// The token was reported lost at t_s; a second report keeps the first time.
  void lost(double t_s) {
    if (!lost_at_) lost_at_ = t_s;
  }
  /// The token is back, or the process was heard otherwise.
  void regained() { lost_at_.reset(); }
  bool suspect() const { return lost_at_.has_value(); }
  /// Lost for confirm_s or more at now_s: the process is taken for dead.
  bool dead(double now_s) const { return lost_at_ && now_s - *lost_at_ >= confirm_s_; }

 private:
  double confirm_s_ = 0.0;
  std::optional<double> lost_at_;
};

/// Whether a missed state DEADLINE makes its writer silent at once: in real
/// time yes (the stream is late, the teammate is not used until heard again);
/// in lockstep wall time is not simulated time, so the miss is counted only.
constexpr bool deadline_means_silent(TimeMode mode) { return mode == TimeMode::kRealtime; }

/// A follower's rule for a leader, in simulated time: lost when its state
/// DEADLINE passed (real time, deadline_means_silent) or its newest state is
/// older than control.neighbor_timeout.
constexpr bool leader_lost(bool deadline_missed, double t_s, double newest_stamp_s,
                           double neighbor_timeout_s) {
  return deadline_missed || t_s - newest_stamp_s > neighbor_timeout_s;
}

/// An agent's view of the simulator (wall clock). The simulator is lost when
/// its token has been lost for confirm_s while matched and no frame came for
/// a lease, or when no frame came for sim_silent_s; decided only on a turn of
/// the agent's own loop that came on time (a stalled agent sees everything
/// silent), once a frame has been seen and while its flight is not done.
class SimulatorHealth {
 public:
  explicit SimulatorHealth(const HealthLimits& limits, double start_s = 0.0)
      : limits_(limits), token_(limits.confirm_s), last_frame_s_(start_s), last_turn_s_(start_s) {}
  /// The agent's loop starts at t_s: silence counts from here.
  void start(double t_s) { last_frame_s_ = last_turn_s_ = t_s; }
  void frame(double t_s) { last_frame_s_ = t_s; }
  void token_lost(double t_s) { token_.lost(t_s); }
  void token_regained() { token_.regained(); }
  /// One turn of the agent's loop at now_s: the silence (s) if the simulator
  /// is lost, else nothing. any_frame: a frame has come; done: this vehicle's
  /// flight is over; matched: the frame reader is matched.
  std::optional<double> turn(double now_s, bool any_frame, bool done, bool matched);

 private:
  HealthLimits limits_;
  TokenHealth token_;
  double last_frame_s_;
  double last_turn_s_;
};

/// The simulator's view of its vehicles' agents (wall clock). A vehicle whose
/// agent has not answered the current tick is lost when its token has been
/// lost for confirm_s and it has not answered for a lease while another live
/// vehicle was heard (the witness rule: this tick in lockstep, within a lease
/// in real time; a stalled simulator hears nobody and cuts nobody; a vehicle
/// alone needs no witness), or hung when it has not answered for agent_hung_s.
/// In lockstep the silence counts from the current tick's frames.
class AgentsHealth {
 public:
  enum class Loss { kLiveliness, kHung, kExited };
  struct Lost {
    std::size_t index;
    Loss reason;
    double silent_s;
  };

  AgentsHealth(std::size_t vehicles, TimeMode mode, const HealthLimits& limits);
  /// Every vehicle counts as having answered at t_s (the flight starts).
  void start(double t_s);
  /// Tick `tick`'s frames went out at t_s.
  void tick_sent(std::uint64_t tick, double t_s);
  /// Vehicle i answered `tick` at t_s.
  void answered(std::size_t i, std::uint64_t tick, double t_s);
  void token_lost(std::size_t i, double t_s) { v_[i].token.lost(t_s); }
  void token_regained(std::size_t i) { v_[i].token.regained(); }
  /// Vehicle i's agent said its flight is over: it is never judged again.
  void done(std::size_t i) { v_[i].done = true; }
  /// Marks and returns the vehicles lost at now_s.
  std::vector<Lost> check(double now_s);
  /// Certain evidence that vehicle i's agent is gone (its launcher saw the
  /// process end, or stopped it): lost at once. Returns whether that is news
  /// (not for a vehicle already lost, nor for one whose flight is over).
  bool exited(std::size_t i);

  bool lost(std::size_t i) const { return v_[i].lost; }
  /// Whether vehicle i's latest answer is for `tick`.
  bool answered_tick(std::size_t i, std::uint64_t tick) const { return v_[i].tick == tick; }

 private:
  struct Vehicle {
    TokenHealth token;
    double last_answer_s = 0.0;
    std::uint64_t tick = ~0ull;
    bool done = false;
    bool lost = false;
  };
  bool others_heard(std::size_t i, double now_s) const;

  TimeMode mode_;
  HealthLimits limits_;
  std::vector<Vehicle> v_;
  std::uint64_t current_tick_ = 0;
  double tick_sent_s_ = 0.0;
};

/// The monitor's silence rule: an agent is lost when no state came from it for
/// monitor_silent_s (wall) while the newest state of the team is monitor_lag_s
/// (simulated) past its own newest. Both: the wall condition keeps delivery
/// jitter at a high real-time factor from counting, the simulated one a stall
/// of the whole team.
constexpr bool silent_while_team_goes_on(const HealthLimits& l, double wall_silent_s,
                                         double sim_lag_s) {
  return wall_silent_s > l.monitor_silent_s && sim_lag_s > l.monitor_lag_s;
}

/// The monitor's token rule: a liveliness token taken for dead (TokenHealth)
/// stands only once the team's newest state is monitor_lag_s (simulated) past
/// the agent's own newest. Under load a live process's assertions come late
/// while its states keep pace with the team's (in lockstep nothing moves
/// without it); a dead process falls behind as the team goes on without it.
constexpr bool token_loss_stands(const HealthLimits& l, double sim_lag_s) {
  return sim_lag_s > l.monitor_lag_s;
}

}  // namespace continuum
