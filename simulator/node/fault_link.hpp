// The simulator's side of injected faults (continuum-launch --fault) and of
// the launcher's evidence (docs/reliability.md): it announces each fault of
// the schedule at the tick it falls due and hears what the launcher did and
// saw. When the clock holds is FaultHold's rule (fault_schedule.hpp); this
// class converts messages and calls it, under its own mutex (the evidence
// arrives on a DDS thread).
//
// Topics (docs/topics.md), with their QoS preset (dds::Qos):
//   writes continuum/sim/fault_notice     kLatched  (every fault due so far)
//   reads  continuum/launch/evidence      kLatched  (cumulative: acted, exited, stopped)
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <set>
#include <vector>

#include "continuum.h"
#include "continuum/dds/dds.hpp"
#include "continuum/fault_schedule.hpp"
#include "continuumPubSubTypes.h"

namespace continuum::sim {

class FaultLink {
 public:
  /// on_gone(id): the launcher reported agent id ended or stopped (once per
  /// agent); on_word(): any news from the launcher. Both run on a DDS
  /// thread, without this class's lock held.
  FaultLink(dds::Participant& p, std::vector<Fault> faults, TimeMode mode, double ack_timeout_s,
            std::function<void(int)> on_gone, std::function<void()> on_word);
  ~FaultLink();
  FaultLink(const FaultLink&) = delete;
  FaultLink& operator=(const FaultLink&) = delete;

  /// The faults due at tick / t_s (simulated), announced; a hold starts at
  /// wall time now_s for those the launcher acts on (lockstep).
  std::vector<FaultHold::Due> due(std::uint64_t tick, double t_s, double now_s);
  FaultHold::State state(double now_s) const;
  /// Wall time (s) by which the current hold times out.
  double hold_until_s() const;
  bool any_faults() const { return !hold_.faults().empty(); }

 private:
  void on_evidence(const msg::LaunchEvidence& e);

  mutable std::mutex mutex_;
  FaultHold hold_;           ///< under mutex_
  std::set<int> gone_;       ///< under mutex_: agents reported
  msg::FaultNotice notice_;  ///< run thread only
  std::function<void(int)> on_gone_;
  std::function<void()> on_word_;
  std::unique_ptr<dds::Writer<msg::FaultNotice, msg::FaultNoticePubSubType>> notice_writer_;
  /// Last: its callback uses everything above.
  std::unique_ptr<dds::Reader<msg::LaunchEvidence, msg::LaunchEvidencePubSubType>> evidence_;
};

}  // namespace continuum::sim
