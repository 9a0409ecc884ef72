#include "continuum/sim/mocap.hpp"

#include <algorithm>

namespace continuum::sim {

GilbertElliott::GilbertElliott(double p_independent, double p_good_to_bad, double p_bad_to_good,
                               double loss_in_bad)
    : p_(p_independent), p_gb_(p_good_to_bad), p_bg_(p_bad_to_good), loss_bad_(loss_in_bad) {}

bool GilbertElliott::lose(NormalSource& rng) {
  // A fixed number of draws per sample keeps the stream aligned whatever the outcome.
  const double u_ind = rng.uniform();
  const double u_bad = rng.uniform();
  const double u_step = rng.uniform();
  const bool lost = u_ind < p_ || (bad_ && u_bad < loss_bad_);
  bad_ = bad_ ? !(u_step < p_bg_) : (u_step < p_gb_);
  return lost;
}

MocapChannel::MocapChannel(const MocapParams& p, std::uint64_t noise_seed, std::uint64_t loss_seed)
    : p_(p),
      noise_rng_(noise_seed),
      loss_rng_(loss_seed),
      loss_(p.loss_probability, p.p_good_to_bad, p.p_bad_to_good, p.loss_in_bad) {}

double MocapChannel::next_measurement_time_s() const {
  return static_cast<double>(next_index_) / p_.rate_hz;
}

void MocapChannel::measure(const Vec3& true_position_m, const Quat& true_attitude) {
  MocapSample s;
  s.stamp_s = next_measurement_time_s();
  ++next_index_;
  ++measured_;
  // Noise is drawn for every sample, lost or not, so loss settings do not shift it.
  const Vec3 dp = p_.position_noise_m * noise_rng_.vec3();
  const Vec3 dr = p_.attitude_noise_rad * noise_rng_.vec3();
  const double jitter = p_.jitter_s * noise_rng_.uniform();
  // The chain is stepped for a cut link too, so a cut does not shift it.
  if (loss_.lose(loss_rng_) || cut_) {
    ++lost_;
    return;
  }
  s.position_m = true_position_m + dp;
  s.attitude = (true_attitude * rotation_from_vector(dr)).normalized();
  Pending pending{s.stamp_s + p_.latency_s + jitter, s};
  auto it = std::upper_bound(queue_.begin(), queue_.end(), pending.delivery_s,
                             [](double t, const Pending& q) { return t < q.delivery_s; });
  queue_.insert(it, pending);
}

void MocapChannel::deliver(double now_s, std::vector<MocapSample>& out) {
  // 1 ns of slack: stamp + latency and the tick time are computed differently
  // and may round apart when they are mathematically equal.
  constexpr double kSlack_s = 1e-9;
  std::size_t n = 0;
  while (n < queue_.size() && queue_[n].delivery_s <= now_s + kSlack_s) {
    out.push_back(queue_[n].sample);
    ++n;
  }
  queue_.erase(queue_.begin(), queue_.begin() + static_cast<std::ptrdiff_t>(n));
  delivered_ += n;
}

}  // namespace continuum::sim
