// Motion-capture channel (Optitrack -> ground station -> XBee -> vehicle):
// samples at a fixed rate of simulated time, white pose noise, a fixed
// latency (plus optional jitter), and packet loss both independent and
// bursty (Gilbert-Elliott two-state chain stepped once per sample).
#pragma once

#include <cstdint>
#include <vector>

#include "continuum/sim/random.hpp"
#include "continuum/sim_params.hpp"

namespace continuum::sim {

/// The loss process alone: one call per sample.
class GilbertElliott {
 public:
  GilbertElliott(double p_independent, double p_good_to_bad, double p_bad_to_good,
                 double loss_in_bad);
  /// Whether this sample is lost; then the chain moves on for the next one.
  bool lose(NormalSource& rng);
  bool bad() const { return bad_; }

 private:
  double p_;
  double p_gb_;
  double p_bg_;
  double loss_bad_;
  bool bad_ = false;
};

class MocapChannel {
 public:
  MocapChannel(const MocapParams& p, std::uint64_t noise_seed, std::uint64_t loss_seed);

  /// Measurement time of the next sample: k / rate_hz for k = 0, 1, 2...
  double next_measurement_time_s() const;
  /// Takes sample k at its measurement time from the true pose there: adds
  /// noise, decides loss, queues it for delivery at stamp + latency (+ jitter).
  void measure(const Vec3& true_position_m, const Quat& true_attitude);
  /// Appends, in delivery order, every queued sample due at `now_s`.
  void deliver(double now_s, std::vector<MocapSample>& out);

  /// The link goes down for good (an injected fault): every sample measured
  /// from now on is lost; those already on their way still arrive.
  void cut() { cut_ = true; }

  std::uint64_t measured_total() const { return measured_; }
  std::uint64_t lost_total() const { return lost_; }
  std::uint64_t delivered_total() const { return delivered_; }

 private:
  struct Pending {
    double delivery_s;
    MocapSample sample;
  };
  MocapParams p_;
  NormalSource noise_rng_;
  NormalSource loss_rng_;
  GilbertElliott loss_;
  std::uint64_t next_index_ = 0;
  std::uint64_t measured_ = 0;
  std::uint64_t lost_ = 0;
  std::uint64_t delivered_ = 0;
  std::vector<Pending> queue_;  ///< sorted by delivery time
  bool cut_ = false;
};

}  // namespace continuum::sim
