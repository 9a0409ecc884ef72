// The impaired in-neighbour link: seeded, bursty (Gilbert-Elliott) loss at the
// configured rates, latency and jitter within bounds, each link its own draw.
#include <gtest/gtest.h>

#include "continuum/agent/link_channel.hpp"

using continuum::LinkParams;
using continuum::agent::LinkChannel;

namespace {

// Mean burst length of lost samples over n offers.
double mean_burst(LinkChannel& c, int n) {
  int bursts = 0, lost = 0;
  bool in_burst = false;
  for (int i = 0; i < n; ++i) {
    const bool kept = c.keep(i / 60.0);
    if (!kept) {
      ++lost;
      if (!in_burst) ++bursts;
    }
    in_burst = !kept;
  }
  return bursts ? static_cast<double>(lost) / bursts : 0.0;
}

TEST(LinkChannel, PerfectByDefault) {
  LinkChannel c(LinkParams{}, 1, 1, 4);
  EXPECT_FALSE(c.impaired());
  for (int i = 0; i < 1000; ++i) EXPECT_TRUE(c.keep(i / 60.0));
  EXPECT_EQ(c.lost(), 0u);
  EXPECT_DOUBLE_EQ(c.release_time(2.0), 2.0);
}

TEST(LinkChannel, BurstyLossAtTheStationaryRate) {
  // Stationary bad-state share p_gb / (p_gb + p_bg) = 0.05 / 0.25 = 20 %, mean
  // burst 1 / p_bg = 5 samples.
  LinkParams p;
  p.p_good_to_bad = 0.05;
  p.p_bad_to_good = 0.2;
  LinkChannel c(p, 7, 1, 4);
  EXPECT_TRUE(c.impaired());
  const double burst = mean_burst(c, 200000);
  const double rate = static_cast<double>(c.lost()) / static_cast<double>(c.offered());
  EXPECT_NEAR(rate, 0.20, 0.01);
  EXPECT_NEAR(burst, 5.0, 0.3);
  // Independent loss at the same rate has bursts of 1 / (1 - 0.2) = 1.25.
  LinkParams q;
  q.loss_probability = 0.2;
  LinkChannel d(q, 7, 1, 4);
  EXPECT_NEAR(mean_burst(d, 200000), 1.25, 0.05);
}

TEST(LinkChannel, SeededAndPerLink) {
  LinkParams p;
  p.p_good_to_bad = 0.05;
  p.p_bad_to_good = 0.2;
  LinkChannel a(p, 3, 1, 4), b(p, 3, 1, 4), other(p, 3, 2, 4), reseeded(p, 4, 1, 4);
  int same_other = 0, same_seed = 0;
  for (int i = 0; i < 5000; ++i) {
    const bool ka = a.keep(i), kb = b.keep(i), ko = other.keep(i), kr = reseeded.keep(i);
    ASSERT_EQ(ka, kb) << i;  // repeatable
    same_other += ka == ko;
    same_seed += ka == kr;
  }
  EXPECT_LT(same_other, 4900);  // every link draws its own sequence
  EXPECT_LT(same_seed, 4900);
}

TEST(LinkChannel, LatencyAndJitter) {
  LinkParams p;
  p.latency_s = 0.05;
  p.jitter_s = 0.02;
  LinkChannel c(p, 1, 1, 4);
  double lo = 1e9, hi = -1e9;
  for (int i = 0; i < 2000; ++i) {
    ASSERT_TRUE(c.keep(1.0));
    const double d = c.release_time(1.0) - 1.0;
    lo = std::min(lo, d);
    hi = std::max(hi, d);
  }
  EXPECT_GE(lo, 0.05);
  EXPECT_LT(hi, 0.07 + 1e-12);
  EXPECT_LT(lo, 0.051);  // the whole range is used
  EXPECT_GT(hi, 0.069);
}

}  // namespace
