// Liveliness tokens: each process says "I am alive" on a topic of its own
// (topics::alive(id), topics::sim_alive()), and whoever must know watches it.
//
// Why a token of its own and MANUAL_BY_TOPIC, not AUTOMATIC liveliness on the
// data writers: in Fast DDS 2.9.1 any remote participant's AUTOMATIC
// assertion renews every AUTOMATIC writer a reader participant knows, whatever
// participant it belongs to (eProsima/Fast-DDS#4373, fixed upstream by #4501
// in 2.10 and later, not in Debian 12's 2.9.1): with three or more processes a
// killed one was never reported lost. MANUAL_BY_TOPIC is renewed per writer,
// by its own heartbeats, and a reliable writer sends one on every
// assert_liveliness(), even with no sample written (a best-effort writer does
// not: only its data would renew it). Measured here (bench/liveliness): with
// four processes on the domain and a 0.5 s lease, a killed AUTOMATIC writer
// was never reported lost, a MANUAL_BY_TOPIC one after 0.50 s.
#pragma once

#include <atomic>
#include <condition_variable>
#include <functional>
#include <mutex>
#include <string>
#include <thread>

#include "continuum.h"
#include "continuum/dds/dds.hpp"
#include "continuumPubSubTypes.h"

namespace continuum::dds {

/// This process is alive: a reliable writer with MANUAL_BY_TOPIC liveliness
/// of `lease_s`, asserted every lease/3 by a thread of its own. It says the
/// process runs, not that its control loop does: the data streams' DEADLINEs
/// watch that.
class AliveToken {
 public:
  AliveToken(Participant& p, const std::string& topic, double lease_s);
  ~AliveToken();
  AliveToken(const AliveToken&) = delete;
  AliveToken& operator=(const AliveToken&) = delete;

 private:
  Participant& p_;
  MatchCounter listener_;
  fdds::DataWriter* writer_ = nullptr;
  std::mutex mutex_;
  std::condition_variable_any cv_;
  std::jthread pump_;  // last: stopped and joined before the writer goes
};

/// Watches one AliveToken. `on_change(false)` (in a Fast DDS thread) when its
/// lease expires while matched: the process died, or stalled a whole lease;
/// `on_change(true)` when it is alive again (and when it first is).
class AliveWatch : private fdds::DataReaderListener {
 public:
  AliveWatch(Participant& p, const std::string& topic, double lease_s,
             std::function<void(bool alive)> on_change);
  ~AliveWatch();
  AliveWatch(const AliveWatch&) = delete;
  AliveWatch& operator=(const AliveWatch&) = delete;

  int matched() const { return matched_.load(); }
  bool alive() const { return alive_.load(); }

 private:
  void on_liveliness_changed(fdds::DataReader*, const fdds::LivelinessChangedStatus& s) override;
  void on_subscription_matched(fdds::DataReader*,
                               const fdds::SubscriptionMatchedStatus& s) override {
    matched_.store(s.current_count);
    if (trace_enabled())
      trace("token reader " + topic_ + " matched " + std::to_string(s.current_count) +
            " writer(s)");
  }
  void on_requested_incompatible_qos(fdds::DataReader*,
                                     const fdds::RequestedIncompatibleQosStatus& s) override;

  Participant& p_;
  std::string topic_;
  std::function<void(bool)> on_change_;
  std::atomic<int> matched_{0};
  std::atomic<bool> alive_{false};
  std::atomic<bool> incompatible_reported_{false};
  fdds::DataReader* reader_ = nullptr;
};

}  // namespace continuum::dds
