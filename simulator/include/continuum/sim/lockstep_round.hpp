// The simulator's exchange with its vehicles' agents, one round per exchange
// tick: the tick's frames go out, each live vehicle's agent answers once, and
// the world steps. In lockstep the round waits for every live vehicle: it
// re-sends the frames once no answer has come for kResendPeriod_s (a volatile
// reader may match just after the first write, a best-effort sample may be
// lost; a re-send costs one duplicate answer, which is ignored), and gives up
// once the round has lasted the lockstep timeout, taking the live vehicles
// still missing for unresponsive. In real time the wall clock paces the ticks:
// a live vehicle whose answer is not in when its tick ends is late and flies on
// its last answer. The flight is done when every vehicle is done, or lost and
// down. When an agent is taken for lost is AgentsHealth's rule
// (peer_health.hpp), which the round feeds, and certain evidence: the
// launcher that started the agent saw its process end (or stopped it). In
// lockstep with that evidence no wall-clock rule cuts a vehicle: a loaded
// machine only slows the round, a dead agent is lost at the tick the round
// waits for, and one that hangs without dying holds the round until it gives
// up.
//
// Times are seconds on the caller's wall clock (steady), one clock per
// instance. Not thread-safe: the node calls it under one mutex.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "continuum/peer_health.hpp"
#include "continuum/time_mode.hpp"

namespace continuum::sim {

class LockstepRound {
 public:
  /// Wall time without an answer after which a lockstep round re-sends its frames.
  static constexpr double kResendPeriod_s = 0.1;

  enum class Step : std::uint8_t {
    kWait,     ///< wait for answers until wake_s
    kResend,   ///< re-send the round's frames, then wait until wake_s
    kAdvance,  ///< every live vehicle answered: the world steps
    kGiveUp,   ///< the round timed out: the flight stops
  };
  struct Decision {
    Step step = Step::kWait;
    double wake_s = 0.0;                    ///< kWait, kResend: look again by then at the latest
    std::vector<AgentsHealth::Lost> lost;   ///< vehicles taken for lost at this look
    std::vector<std::size_t> unresponsive;  ///< kGiveUp: the live vehicles that did not answer
  };

  /// timeout_s: wall time a lockstep round waits for its answers; > 0.
  /// Throws std::invalid_argument otherwise.
  LockstepRound(std::size_t vehicles, TimeMode mode, const HealthLimits& limits, double timeout_s);

  /// The launcher that started every agent reports their ends (exited()): in
  /// lockstep the lease and hung rules are off from now on.
  void trust_evidence() { evidence_ = true; }
  /// Certain evidence that vehicle i's agent is gone: lost at once (the next
  /// look() or check() says so). Returns whether it counts: not for a vehicle
  /// already lost or done.
  bool exited(std::size_t i, double now_s);

  /// The flight starts at t_s: every vehicle counts as having answered then.
  void start(double t_s);
  /// A new round for exchange tick `tick`: no answers yet.
  void begin(std::uint64_t tick);
  /// The round's frames went out at t_s.
  void sent(double t_s);
  /// Vehicle i's answer for `tick` at t_s, saying whether its flight is over.
  /// Returns whether it counts: a duplicate (of a re-sent frame), an answer of
  /// another tick or of a lost vehicle does not.
  bool answer(std::size_t i, std::uint64_t tick, bool flight_done, double t_s);
  /// Vehicle i's agent's liveliness token went (alive false) or came back at
  /// t_s. Returns whether a loss counts: only while flying, for a vehicle
  /// neither lost nor done (before the first tick a lost token is a process
  /// that has not started properly).
  /// In lockstep with the launcher's evidence no loss counts.
  bool token(std::size_t i, bool alive, double t_s);
  /// Whether a missed DEADLINE of vehicle i's answers counts: only while
  /// flying (before the first tick and after the flight the stream rightly
  /// pauses), for a vehicle neither lost nor done.
  bool deadline_counts(std::size_t i) const;

  /// Lockstep: what to do at now_s, after the frames went out or a wake-up.
  Decision look(double now_s);
  /// Real time: marks and returns the vehicles taken for lost at now_s.
  std::vector<AgentsHealth::Lost> check(double now_s);
  /// The live vehicles without an answer for this round (at the end of a
  /// real-time tick: the late ones).
  std::vector<std::size_t> missing() const;
  /// Whether every vehicle is done, or lost and down (down[i]: vehicle i is
  /// on the ground or falling with its motors stopped). A lost vehicle cannot
  /// say it is done: the others finishing ends the flight.
  bool all_done(const std::vector<bool>& down) const;
  /// The flight is over: nothing counts as missed any more.
  void finish() { over_ = true; }

  bool lost(std::size_t i) const { return health_.lost(i); }
  /// Vehicle i's agent said (in its latest answer) that its flight is over.
  bool done(std::size_t i) const { return done_[i]; }

 private:
  std::size_t live() const;
  bool wall_rules_off() const { return evidence_ && mode_ == TimeMode::kLockstep; }

  AgentsHealth health_;
  TimeMode mode_;
  double timeout_s_;
  std::vector<bool> done_;
  std::uint64_t tick_ = 0;
  std::size_t answers_ = 0;
  double sent_s_ = 0.0;
  double quiet_since_s_ = 0.0;  ///< the frames went out, were re-sent, or an answer came
  bool started_ = false;
  bool over_ = false;
  bool evidence_ = false;
  std::vector<AgentsHealth::Lost> exited_;  ///< lost by evidence, not yet said
};

}  // namespace continuum::sim
