// An impaired radio link for one in-neighbour stream (the paper's XBee drops
// packets in bursts): Gilbert-Elliott loss, a fixed latency and uniform jitter,
// applied by the receiving agent to the teammate states it takes from DDS.
// Seeded and stepped once per received sample, in the order samples arrive
// (reliable DDS keeps that order per topic), so a lockstep run stays repeatable.
#pragma once

#include <cstdint>
#include <deque>
#include <optional>
#include <random>

#include "continuum/fault_params.hpp"

namespace continuum::agent {

class LinkChannel {
 public:
  /// seed: the team's simulation seed; from/to: the link's ends, so every
  /// link draws its own sequence.
  LinkChannel(const LinkParams& p, std::uint64_t seed, int from, int to);

  /// Offers a sample stamped stamp_s; false when the link loses it. A kept
  /// sample is deliverable from release_time(stamp) on.
  bool keep(double stamp_s);
  double release_time(double stamp_s) const { return stamp_s + p_.latency_s + jitter_; }

  std::uint64_t offered() const { return offered_; }
  std::uint64_t lost() const { return lost_; }
  bool impaired() const;  ///< any loss, latency or jitter configured

 private:
  double uniform();  ///< [0, 1) from the raw bits: same on every library

  LinkParams p_;
  std::mt19937_64 rng_;
  bool bad_ = false;
  double jitter_ = 0.0;  ///< of the last kept sample
  std::uint64_t offered_ = 0, lost_ = 0;
};

}  // namespace continuum::agent
