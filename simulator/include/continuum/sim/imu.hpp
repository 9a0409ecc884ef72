// Inertial sensors (MPU-9250-like) and the onboard attitude estimate.
#pragma once

#include <cstdint>

#include "continuum/sim/random.hpp"
#include "continuum/sim_params.hpp"

namespace continuum::sim {

/// Gyro and accelerometer: truth + bias + white noise; the biases start from
/// N(0, initial^2) and random-walk. Per-sample white sigma = density * sqrt(rate).
class ImuModel {
 public:
  ImuModel(const ImuParams& p, double sample_rate_hz, std::uint64_t seed);

  /// `specific_force_body` is (a - g) in body axes: +g on body z at rest.
  ImuSample sample(double time_s, const Vec3& true_rate_body, const Vec3& specific_force_body);

  const Vec3& gyro_bias_rad_s() const { return gyro_bias_; }
  const Vec3& accel_bias_m_s2() const { return accel_bias_; }
  double gyro_sigma_rad_s() const { return gyro_sigma_; }

 private:
  NormalSource rng_;
  double gyro_sigma_;
  double accel_sigma_;
  double gyro_walk_;  ///< per-sample bias step sigma
  double accel_walk_;
  Vec3 gyro_bias_;
  Vec3 accel_bias_;
};

/// Stand-in for the vehicle's EKF output (the EKF itself is not simulated):
/// attitude = truth rotated by (Gauss-Markov bias + white noise), body rates
/// = truth + white noise.
class AttitudeEstimateModel {
 public:
  AttitudeEstimateModel(const AttitudeEstimateParams& p, double sample_rate_hz, std::uint64_t seed);

  AttitudeEstimate sample(double time_s, const Quat& true_attitude, const Vec3& true_rate_body);
  const Vec3& bias_rad() const { return bias_.value(); }

 private:
  AttitudeEstimateParams p_;
  double dt_;
  NormalSource rng_;
  GaussMarkov3 bias_;
};

}  // namespace continuum::sim
