// Faults injected in simulated time (continuum-launch --fault KIND@T[:AGENT],
// docs/reliability.md): what a spec says, and the rule by which the
// simulator holds its clock while the launcher acts on a fault. The launcher
// hands the schedule to the simulator; at the first tick whose simulated time
// is T or later the simulator announces the fault and, in lockstep, sends no
// frame until the launcher has said it acted (or a bounded wall time has
// passed), so that the fault lands at the same tick in every run. In real time
// nothing holds: the fault acts when the simulator's clock passes T, as soon
// as the launcher hears of it, which no run reproduces.
#pragma once

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "continuum/time_mode.hpp"

namespace continuum {

enum class FaultKind : std::uint8_t {
  kKill = 1,       ///< the launcher SIGKILLs the agent and reaps it
  kStop = 2,       ///< the launcher SIGSTOPs the agent (it hangs, alive)
  kMocapLoss = 3,  ///< the simulator drops every later mocap sample of the vehicle
  kLinkCut = 4,    ///< the agent writes no state from T on (its teammates hear nothing)
  kSimKill = 5,    ///< the launcher SIGKILLs the simulator
};

/// "kill", "stop", "mocap-loss", "link-cut", "sim-kill".
const char* to_string(FaultKind k);

struct Fault {
  FaultKind kind = FaultKind::kKill;
  double at_s = 0.0;  ///< simulated time (s) from which it acts
  int agent = 0;      ///< the agent it strikes; 0 for sim-kill
};

/// "kill@10.42:5", the spec that parse_fault reads back to the same fault.
std::string to_spec(const Fault& f);

/// A bad --fault spec; what() names it and says what was expected.
class FaultSpecError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Parses KIND@T[:AGENT]: T a finite simulated time >= 0 (s); AGENT a
/// positive agent id, required for every kind but sim-kill, which takes none.
/// Throws FaultSpecError.
Fault parse_fault(const std::string& spec);

/// Checks faults against the team's agent ids: every agent named exists, at
/// most one sim-kill, at most one kill or stop per agent (a dead agent cannot
/// be struck again), at most one link-cut per agent. Empty, or the first problem, naming its spec.
std::string check_faults(const std::vector<Fault>& faults, const std::vector<int>& agent_ids);

/// Whether the launcher acts on the fault (kill, stop, sim-kill): only then
/// does the simulator hold its clock for it. The simulator applies
/// mocap-loss itself and the agent link-cut, each at its simulated time.
constexpr bool launcher_acts(FaultKind k) {
  return k == FaultKind::kKill || k == FaultKind::kStop || k == FaultKind::kSimKill;
}

/// The simulator's rule for a schedule: which faults fall due at a tick and
/// whether the clock holds for one. Faults are numbered (seq, from 1) in the
/// order they fall: by time, then in the order given. Times of the hold are
/// the caller's wall clock (s).
class FaultHold {
 public:
  /// ack_timeout_s: wall time the simulator holds for the launcher's word; > 0.
  /// Throws std::invalid_argument otherwise.
  FaultHold(std::vector<Fault> faults, TimeMode mode, double ack_timeout_s);

  struct Due {
    std::uint32_t seq;
    Fault fault;
  };
  /// The faults not yet due before and due at simulated time t_s, in order,
  /// each once. A fault the launcher acts on starts a hold in lockstep, at
  /// wall time now_s (held() until acked or timed out).
  std::vector<Due> due(double t_s, double now_s);

  enum class State : std::uint8_t {
    kFree,      ///< no hold: the clock runs
    kHeld,      ///< waiting for the launcher's word
    kTimedOut,  ///< the launcher did not answer in time: the flight stops
  };
  State state(double now_s) const;
  /// The launcher acted on fault seq. Returns whether that ends a hold
  /// (any other seq, or a second word, does not).
  bool acked(std::uint32_t seq);
  /// The seqs the current hold waits for (empty when free).
  const std::vector<std::uint32_t>& waiting() const { return waiting_; }
  /// Wall time (s) by which the current hold times out.
  double hold_until_s() const { return hold_since_s_ + timeout_s_; }
  const std::vector<Fault>& faults() const { return faults_; }

 private:
  std::vector<Fault> faults_;  ///< in the order they fall
  TimeMode mode_;
  double timeout_s_;
  std::size_t next_ = 0;  ///< the first fault not yet due
  std::vector<std::uint32_t> waiting_;
  std::vector<std::uint32_t> acked_;
  double hold_since_s_ = 0.0;
};

}  // namespace continuum
