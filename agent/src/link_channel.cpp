#include "continuum/agent/link_channel.hpp"

namespace continuum::agent {

LinkChannel::LinkChannel(const LinkParams& p, std::uint64_t seed, int from, int to)
    : p_(p),
      rng_(seed * 0x9E3779B97F4A7C15ull ^ (static_cast<std::uint64_t>(from) << 32) ^
           static_cast<std::uint64_t>(to) ^ 0x4C494E4Bull) {}

double LinkChannel::uniform() { return static_cast<double>(rng_() >> 11) * 0x1.0p-53; }

bool LinkChannel::impaired() const {
  return p_.loss_probability > 0.0 || p_.p_good_to_bad > 0.0 || p_.latency_s > 0.0 ||
         p_.jitter_s > 0.0;
}

bool LinkChannel::keep(double /*stamp_s*/) {
  ++offered_;
  // The chain steps once per sample, then the state decides the loss, as the
  // simulator's mocap channel does (simulator/src/mocap.cpp).
  if (bad_) {
    if (uniform() < p_.p_bad_to_good) bad_ = false;
  } else {
    if (uniform() < p_.p_good_to_bad) bad_ = true;
  }
  const double u_burst = uniform(), u_indep = uniform(), u_jitter = uniform();
  const bool lost = (bad_ && u_burst < p_.loss_in_bad) || u_indep < p_.loss_probability;
  if (lost) {
    ++lost_;
    return false;
  }
  jitter_ = p_.jitter_s * u_jitter;
  return true;
}

}  // namespace continuum::agent
