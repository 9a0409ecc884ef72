// The launcher's side of injected faults and of its evidence (docs/
// reliability.md): it hears the simulator announce each fault of --fault as
// it falls due, and tells the simulator, cumulatively, which faults it acted
// on and which agents it saw end (waitpid) or stopped. The launcher decides
// what to do with a fault (team_flight.cpp); this class only converts.
//
// Reads:  continuum/sim/fault_notice   (FaultNotice, latched)
// Writes: continuum/launch/evidence    (LaunchEvidence, latched, keep last 1)
#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <set>
#include <vector>

#include "continuum.h"
#include "continuum/dds/dds.hpp"
#include "continuum/fault_schedule.hpp"
#include "continuumPubSubTypes.h"

namespace continuum::launch {

class FaultInjector {
 public:
  explicit FaultInjector(dds::Participant& p);
  ~FaultInjector();
  FaultInjector(const FaultInjector&) = delete;
  FaultInjector& operator=(const FaultInjector&) = delete;

  struct Due {
    std::uint32_t seq;
    Fault fault;
    std::uint64_t tick;
    double time_s;  ///< the simulated time of the tick it fell due at
  };
  /// The faults announced since the last call, each once, in order.
  std::vector<Due> take_due();
  /// Evidence, published at once (cumulative): fault seq was acted on; agent
  /// id's process ended; agent id was stopped.
  void acted(std::uint32_t seq);
  void exited(int id);
  void stopped(int id);

 private:
  void on_notice(const msg::FaultNotice& n);
  void publish();  ///< under mutex_

  std::mutex mutex_;
  std::set<std::uint32_t> seen_;  ///< under mutex_
  std::vector<Due> due_;          ///< under mutex_: announced, not yet taken
  msg::LaunchEvidence evidence_;  ///< under mutex_
  std::unique_ptr<dds::Writer<msg::LaunchEvidence, msg::LaunchEvidencePubSubType>> writer_;
  /// Last: its callback uses everything above.
  std::unique_ptr<dds::Reader<msg::FaultNotice, msg::FaultNoticePubSubType>> notices_;
};

}  // namespace continuum::launch
