// Pairs the simulator's ground truth of tick k with every agent's state of
// tick k into one Sample. Each source delivers in tick order (reliable DDS
// readers), so once a later tick is complete an incomplete earlier one can
// never complete: it is dropped and counted.
#pragma once

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "continuum/monitor/evaluator.hpp"
#include "continuum/types.hpp"

namespace continuum::monitor {

/// One agent's published state (AgentState without DDS).
struct StateFrame {
  int id = 0;
  int topic_id = 0;  ///< agent whose topic carried it (0: not known, taken as `id`)
  std::uint64_t tick = 0;
  double stamp_s = 0.0;
  FlightMode mode = FlightMode::kIdle;
  Vec3 position_m = Vec3::Zero();
  Vec3 velocity_m_s = Vec3::Zero();
  Vec3 desired_position_m = Vec3::Zero();
  Vec3 global_desired_m = Vec3::Zero();
  bool mission_complete = false;
  std::uint64_t config_fingerprint = 0;
  // What the agent reports of the faults it met (AgentState, cumulative).
  bool using_fallback = false;  ///< a local follower flying its global position
  std::uint32_t mocap_gaps = 0;
  std::uint32_t stale_neighbor_events = 0;
  std::uint32_t link_lost = 0;
  std::uint32_t rejected_samples = 0;
  std::uint32_t deadlines_missed = 0;  ///< DDS DEADLINEs the agent missed while flying
  std::uint32_t guard_breaches = 0;    ///< onboard guard checks that found a breach
  bool guard_tripped = false;          ///< the guard took the vehicle off the plan
};

/// The simulator's ground truth of one tick (GroundTruth without DDS).
struct TruthFrame {
  std::uint64_t tick = 0;
  double time_s = 0.0;
  std::map<int, Vec3> positions_m;
  std::map<int, Quat> attitudes;  ///< body to world, per vehicle
  std::uint32_t contacts = 0;
  std::set<int> crashed;
  /// Vehicles not flying: on the ground, crashed, or with their motors stopped.
  std::set<int> down;
};

/// Where r_i comes from.
enum class PositionSource {
  kAuto,      ///< ground truth; estimates if none arrives (see SampleAssembler)
  kTruth,     ///< ground truth only (waits for it)
  kEstimate,  ///< the agents' own estimates (a real flight: no simulator)
};
const char* to_string(PositionSource s);

class SampleAssembler {
 public:
  /// ids: every agent of the team. With kAuto, the assembler switches to
  /// estimates for good when states spanning truth_wait_s of simulated time
  /// (stamp of the newest minus the oldest state received) have arrived and
  /// no ground truth has; truth arriving later is then ignored.
  SampleAssembler(std::vector<int> ids, PositionSource source, double truth_wait_s = 1.0);

  void add_truth(const TruthFrame& f);
  /// Frames from agents not in the team are counted and ignored.
  void add_state(const StateFrame& f);

  /// The agent's process died (liveliness lost): from now on a tick is
  /// complete without its state, which is held at its last one (positions
  /// still come from the ground truth, which shows the vehicle falling).
  void mark_lost(int id);
  const std::set<int>& lost() const { return lost_; }

  /// Complete samples in tick order since the last call.
  std::vector<Sample> take_ready();

  /// kTruth or kEstimate once decided; kAuto while still waiting.
  PositionSource source() const { return source_; }
  bool truth_seen() const { return truth_seen_; }
  std::size_t dropped() const { return dropped_; }  ///< ticks that never completed
  std::size_t pending() const { return pending_.size(); }
  /// The latest ground truth (contacts, crashes), if any.
  const std::optional<TruthFrame>& latest_truth() const { return latest_truth_; }

  /// Pending ticks beyond this many are dropped oldest first (a source that
  /// stopped must not grow memory without bound): 4096 states at 60 Hz is
  /// over a minute of flight.
  static constexpr std::size_t kMaxPending = 4096;

 private:
  struct Pending {
    std::optional<TruthFrame> truth;
    std::map<int, StateFrame> states;
  };
  bool complete(const Pending& p) const;
  // Emits tick `it` as a sample, dropping every earlier pending tick.
  void emit(std::map<std::uint64_t, Pending>::iterator it);
  // Emits what is complete: the given tick, or any tick (after a source switch).
  void settle(std::optional<std::uint64_t> tick);

  std::vector<int> ids_;
  std::set<int> idset_;
  PositionSource source_;
  double truth_wait_s_;
  bool truth_seen_ = false;
  std::optional<double> first_stamp_;
  std::map<std::uint64_t, Pending> pending_;
  std::vector<Sample> ready_;
  std::optional<std::uint64_t> last_emitted_;
  std::optional<TruthFrame> latest_truth_;
  std::set<int> lost_;
  std::map<int, StateFrame> last_state_;
  std::size_t dropped_ = 0;
};

}  // namespace continuum::monitor
