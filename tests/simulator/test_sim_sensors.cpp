// Sensors: mocap rate, latency and loss; IMU noise and bias; attitude estimate.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "continuum/sim/imu.hpp"
#include "continuum/sim/mocap.hpp"
#include "continuum/sim/world.hpp"

namespace continuum::sim {
namespace {

struct Stats {
  double mean = 0.0;
  double sigma = 0.0;
};

Stats stats(const std::vector<double>& x) {
  Stats s;
  for (double v : x) s.mean += v;
  s.mean /= static_cast<double>(x.size());
  for (double v : x) s.sigma += (v - s.mean) * (v - s.mean);
  s.sigma = std::sqrt(s.sigma / static_cast<double>(x.size() - 1));
  return s;
}

TEST(Mocap, RateIsSixtyHertzAndLatencyFortyMilliseconds) {
  SimulationParams p;
  World w(p, {{1, Vec3(0.0, 0.0, 0.0)}});
  const double period = w.control_period_s();
  std::vector<MocapSample> got;
  std::vector<std::uint64_t> ticks;
  while (w.time_s() < 10.0 - 1e-9) {
    w.step();
    for (const MocapSample& m : w.sensors(1).mocap) {
      got.push_back(m);
      ticks.push_back(w.tick());
      // Delivered in the first tick at or after stamp + 40 ms.
      const double delay = w.time_s() - m.stamp_s;
      EXPECT_GE(delay, p.mocap.latency_s - 1e-9);
      EXPECT_LT(delay, p.mocap.latency_s + period - 1e-9);
    }
    EXPECT_LE(w.sensors(1).mocap.size(), 1u);
  }
  // Stamps 0, 1/60, ... up to 10 s - 40 ms: 598 samples.
  ASSERT_EQ(got.size(), 598u);
  for (std::size_t k = 0; k < got.size(); ++k)
    EXPECT_NEAR(got[k].stamp_s, static_cast<double>(k) / 60.0, 1e-12);
  for (std::size_t k = 1; k < ticks.size(); ++k) {
    const double gap = static_cast<double>(ticks[k] - ticks[k - 1]) * period;
    EXPECT_NEAR(gap, 1.0 / 60.0, period + 1e-12);
  }
  EXPECT_EQ(w.sensors(1).mocap_lost_total, 0u);
}

TEST(Mocap, ACutLinkDeliversOnlyWhatWasAlreadyOnItsWay) {
  SimulationParams p;
  World w(p, {{1, Vec3(0.0, 0.0, 0.0)}, {2, Vec3(1.0, 0.0, 0.0)}});
  while (w.time_s() < 1.0 - 1e-9) w.step();
  w.cut_mocap(1);
  const double cut_s = w.time_s();
  std::size_t after_cut = 0, other = 0;
  while (w.time_s() < 2.0 - 1e-9) {
    w.step();
    for (const MocapSample& m : w.sensors(1).mocap) {
      EXPECT_LE(m.stamp_s, cut_s + 1e-9);  // measured before the cut
      ++after_cut;
    }
    other += w.sensors(2).mocap.size();
  }
  EXPECT_LE(after_cut, 3u);  // the 40 ms of latency: two or three samples
  EXPECT_EQ(w.sensors(1).mocap_lost_total, 60u);
  EXPECT_EQ(other, 60u);  // the other vehicle's link is untouched
  EXPECT_EQ(w.sensors(2).mocap_lost_total, 0u);
}

TEST(Mocap, StampIsTheTrueMeasurementTimeOfAMovingVehicle) {
  SimulationParams p;
  p.vehicle.drag_N_s_m = Vec3::Zero();
  p.mocap.position_noise_m = 0.0;
  World w(p, {{1, Vec3(0.0, 0.0, 50.0)}});  // free fall: z(t) = 50 - g t^2 / 2
  int checked = 0;
  while (w.time_s() < 1.0) {
    w.step();
    for (const MocapSample& m : w.sensors(1).mocap) {
      const double z = 50.0 - 0.5 * 9.81 * m.stamp_s * m.stamp_s;
      EXPECT_NEAR(m.position_m.z(), z, 1e-6) << m.stamp_s;
      ++checked;
    }
  }
  EXPECT_GT(checked, 50);
}

TEST(Mocap, NoiseHasTheConfiguredSigma) {
  MocapParams p;
  MocapChannel ch(p, 11, 12);
  std::vector<double> x, ang;
  const Quat q(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  for (int k = 0; k < 20000; ++k) {
    ch.measure(Vec3(1.0, 2.0, 3.0), q);
    std::vector<MocapSample> out;
    ch.deliver(1e9, out);
    ASSERT_EQ(out.size(), 1u);
    x.push_back(out[0].position_m.x() - 1.0);
    ang.push_back(q.angularDistance(out[0].attitude));
  }
  const Stats s = stats(x);
  std::printf("mocap noise: sigma x %.4g m, mean angle %.4g rad\n", s.sigma, stats(ang).mean);
  EXPECT_NEAR(s.mean, 0.0, 4.0 * p.position_noise_m / std::sqrt(20000.0));
  EXPECT_NEAR(s.sigma, p.position_noise_m, 0.03 * p.position_noise_m);
  // Angle of a 3-D isotropic error: Maxwell, mean 2 sigma sqrt(2/pi).
  const double expected = 2.0 * p.attitude_noise_rad * std::sqrt(2.0 / std::numbers::pi);
  EXPECT_NEAR(stats(ang).mean, expected, 0.03 * expected);
}

TEST(Mocap, IndependentLossRate) {
  MocapParams p;
  p.loss_probability = 0.1;
  MocapChannel ch(p, 1, 2);
  const int n = 100000;
  for (int k = 0; k < n; ++k) ch.measure(Vec3::Zero(), Quat::Identity());
  const double rate = static_cast<double>(ch.lost_total()) / n;
  std::printf("independent loss: rate %.4f\n", rate);
  // 4 binomial sigmas: sqrt(0.1 * 0.9 / n) = 0.00095.
  EXPECT_NEAR(rate, 0.1, 0.004);
  std::vector<MocapSample> out;
  ch.deliver(1e9, out);
  EXPECT_EQ(out.size() + ch.lost_total(), static_cast<std::size_t>(n));
}

TEST(Mocap, GilbertElliottBurstLengthAndLossRate) {
  const double p_gb = 0.02, p_bg = 0.25;
  GilbertElliott ge(0.0, p_gb, p_bg, 1.0);
  NormalSource rng(99);
  const int n = 200000;
  int lost = 0, bursts = 0;
  bool prev = false;
  for (int k = 0; k < n; ++k) {
    const bool l = ge.lose(rng);
    lost += l;
    bursts += (l && !prev);
    prev = l;
  }
  const double mean_burst = static_cast<double>(lost) / bursts;
  std::printf("Gilbert-Elliott: mean burst %.3f samples, loss rate %.4f\n", mean_burst,
              static_cast<double>(lost) / n);
  EXPECT_NEAR(mean_burst, 1.0 / p_bg, 0.2);                                 // 4.0 samples
  EXPECT_NEAR(static_cast<double>(lost) / n, p_gb / (p_gb + p_bg), 0.006);  // 0.074
}

TEST(Mocap, LossIsCountedInTheSensorFrame) {
  SimulationParams p;
  p.mocap.loss_probability = 0.5;
  World w(p, {{1, Vec3::Zero()}});
  std::uint64_t delivered = 0;
  while (w.time_s() < 5.0) {
    w.step();
    delivered += w.sensors(1).mocap.size();
  }
  const std::uint64_t lost = w.sensors(1).mocap_lost_total;
  EXPECT_GT(lost, 100u);
  EXPECT_GT(delivered, 100u);
  // Samples 0..297 (stamped by 5 s - 40 ms) are delivered or lost; 298..300
  // are measured, and counted if lost, but not yet due.
  EXPECT_GE(lost + delivered, 298u);
  EXPECT_LE(lost + delivered, 301u);
}

TEST(Imu, NoiseSigmaAndBiasFromConfig) {
  ImuParams p;
  p.gyro_bias_initial_rad_s = 0.0;
  p.accel_bias_initial_m_s2 = 0.0;
  p.gyro_bias_walk_rad_s2_rt_hz = 0.0;
  p.accel_bias_walk_m_s3_rt_hz = 0.0;
  const double rate = 400.0;
  ImuModel imu(p, rate, 5);
  std::vector<double> gx, az;
  for (int k = 0; k < 20000; ++k) {
    const ImuSample s = imu.sample(k / rate, Vec3(0.1, 0.0, 0.0), Vec3(0.0, 0.0, 9.81));
    gx.push_back(s.gyro_rad_s.x());
    az.push_back(s.accel_m_s2.z());
  }
  const double gs = p.gyro_noise_density_rad_s_rt_hz * std::sqrt(rate);
  const double as = p.accel_noise_density_m_s2_rt_hz * std::sqrt(rate);
  EXPECT_NEAR(imu.gyro_sigma_rad_s(), gs, 1e-15);
  EXPECT_NEAR(stats(gx).sigma, gs, 0.03 * gs);
  EXPECT_NEAR(stats(gx).mean, 0.1, 4.0 * gs / std::sqrt(20000.0));
  EXPECT_NEAR(stats(az).sigma, as, 0.03 * as);
  EXPECT_NEAR(stats(az).mean, 9.81, 4.0 * as / std::sqrt(20000.0));
}

TEST(Imu, BiasRandomWalkGrowsLikeSqrtTime) {
  ImuParams p;
  p.gyro_bias_initial_rad_s = 0.0;
  const double rate = 400.0;
  const int runs = 200, samples = 2000;  // 5 s each
  std::vector<double> final_bias;
  for (int r = 0; r < runs; ++r) {
    ImuModel imu(p, rate, 1000 + r);
    for (int k = 0; k < samples; ++k) imu.sample(k / rate, Vec3::Zero(), Vec3::Zero());
    final_bias.push_back(imu.gyro_bias_rad_s().x());
  }
  const double expected = p.gyro_bias_walk_rad_s2_rt_hz * std::sqrt(samples / rate);
  EXPECT_NEAR(stats(final_bias).sigma, expected, 0.2 * expected);  // 4 standard errors
}

TEST(Imu, AccelerometerReadsPlusGAtRest) {
  SimulationParams p;
  World w(p, {{1, Vec3::Zero()}});
  std::vector<double> az, ax;
  for (int k = 0; k < 2000; ++k) {
    w.step();
    az.push_back(w.sensors(1).imu.accel_m_s2.z());
    ax.push_back(w.sensors(1).imu.accel_m_s2.x());
    EXPECT_DOUBLE_EQ(w.sensors(1).imu.stamp_s, w.time_s());
  }
  // Bias is drawn with sigma 0.05 m/s^2 per axis: 5 sigma covers it.
  EXPECT_NEAR(stats(az).mean, 9.81, 0.25);
  EXPECT_NEAR(stats(ax).mean, 0.0, 0.25);
  EXPECT_GT(stats(az).sigma, 0.5 * p.imu.accel_noise_density_m_s2_rt_hz * 20.0);
}

TEST(AttitudeEstimate, ErrorIsSmallAndHasTheConfiguredSize) {
  AttitudeEstimateParams p;
  AttitudeEstimateModel m(p, 400.0, 3);
  const Quat q(Eigen::AngleAxisd(1.0, Vec3(1, 1, 0).normalized()));
  std::vector<double> ang, wx;
  for (int k = 0; k < 40000; ++k) {  // 100 s, 10 correlation times
    const AttitudeEstimate e = m.sample(k / 400.0, q, Vec3(0.2, 0.0, 0.0));
    ang.push_back(q.angularDistance(e.attitude));
    wx.push_back(e.rate_rad_s.x());
  }
  const double rms_axis =
      std::sqrt(p.bias_sigma_rad * p.bias_sigma_rad + p.noise_rad * p.noise_rad);
  double max_ang = 0.0;
  for (double a : ang) max_ang = std::max(max_ang, a);
  EXPECT_LT(max_ang, 6.0 * rms_axis * std::sqrt(3.0));
  EXPECT_GT(stats(ang).mean, 0.2 * rms_axis);
  EXPECT_NEAR(stats(wx).mean, 0.2, 5.0 * p.rate_noise_rad_s / 200.0);
  EXPECT_NEAR(stats(wx).sigma, p.rate_noise_rad_s, 0.03 * p.rate_noise_rad_s);
}

}  // namespace
}  // namespace continuum::sim
