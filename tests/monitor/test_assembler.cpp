// Pairing ground truth with agent states by tick.
#include <gtest/gtest.h>

#include "continuum/monitor/assembler.hpp"
#include "fixture.hpp"

namespace cm = continuum::monitor;
using cm::testing::state;
using continuum::Vec3;

namespace {

cm::TruthFrame truth(std::uint64_t tick, double t, const std::vector<int>& ids, double x = 9.0) {
  cm::TruthFrame f;
  f.tick = tick;
  f.time_s = t;
  for (int id : ids) f.positions_m[id] = {x, static_cast<double>(id), 1.5};
  return f;
}

}  // namespace

TEST(SampleAssembler, PairsTruthAndStatesOfTheSameTickInAnyArrivalOrder) {
  cm::SampleAssembler a({1, 2}, cm::PositionSource::kAuto);
  a.add_state(state(1, 7, 0.0175, {1, 0, 1}, {1, 0, 1.5}));
  a.add_truth(truth(7, 0.0175, {1, 2}));
  EXPECT_TRUE(a.take_ready().empty());
  a.add_state(state(2, 7, 0.0175, {2, 0, 1}, {2, 0, 1.5}));
  auto s = a.take_ready();
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].tick, 7u);
  EXPECT_DOUBLE_EQ(s[0].time_s, 0.0175);
  const auto& in = s[0].agents.at(2);
  EXPECT_EQ(in.position_m, Vec3(9, 2, 1.5));  // the truth is r_i
  EXPECT_EQ(in.estimate_m, Vec3(2, 0, 1));
  ASSERT_TRUE(in.truth_m.has_value());
  EXPECT_EQ(in.local_desired_m, Vec3(2, 0, 1.5));
  EXPECT_EQ(a.source(), cm::PositionSource::kTruth);
  // Truth last.
  a.add_state(state(1, 14, 0.035, {1, 0, 1}, {1, 0, 1.5}));
  a.add_state(state(2, 14, 0.035, {2, 0, 1}, {2, 0, 1.5}));
  EXPECT_TRUE(a.take_ready().empty());
  a.add_truth(truth(14, 0.035, {1, 2}));
  EXPECT_EQ(a.take_ready().size(), 1u);
  EXPECT_EQ(a.dropped(), 0u);
}

TEST(SampleAssembler, TheTruthsAttitudeGoesWithItsPosition) {
  cm::SampleAssembler a({1, 2}, cm::PositionSource::kAuto);
  auto f = truth(7, 0.0175, {1, 2});
  const continuum::Quat q(Eigen::AngleAxisd(0.3, Vec3::UnitZ()));
  f.attitudes[2] = q;  // vehicle 1's attitude not given
  a.add_truth(f);
  a.add_state(state(1, 7, 0.0175, {1, 0, 1}, {1, 0, 1.5}));
  a.add_state(state(2, 7, 0.0175, {2, 0, 1}, {2, 0, 1.5}));
  const auto s = a.take_ready();
  ASSERT_EQ(s.size(), 1u);
  EXPECT_FALSE(s[0].agents.at(1).attitude.has_value());
  ASSERT_TRUE(s[0].agents.at(2).attitude.has_value());
  EXPECT_TRUE(s[0].agents.at(2).attitude->isApprox(q));
  // Estimates only (no truth): no attitude.
  cm::SampleAssembler e({1}, cm::PositionSource::kEstimate);
  e.add_state(state(1, 7, 0.0175, {1, 0, 1}, {1, 0, 1.5}));
  const auto se = e.take_ready();
  ASSERT_EQ(se.size(), 1u);
  EXPECT_FALSE(se[0].agents.at(1).attitude.has_value());
}

TEST(SampleAssembler, AnEarlierTickThatCanNoLongerCompleteIsDropped) {
  cm::SampleAssembler a({1, 2}, cm::PositionSource::kTruth);
  a.add_truth(truth(0, 0.0, {1, 2}));
  a.add_state(state(1, 0, 0.0, Vec3::Zero(), Vec3::Zero()));  // agent 2's tick-0 state never comes
  a.add_truth(truth(7, 0.0175, {1, 2}));
  a.add_state(state(1, 7, 0.0175, Vec3::Zero(), Vec3::Zero()));
  a.add_state(state(2, 7, 0.0175, Vec3::Zero(), Vec3::Zero()));
  const auto s = a.take_ready();
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].tick, 7u);
  EXPECT_EQ(a.dropped(), 1u);
  EXPECT_EQ(a.pending(), 0u);
  // A straggler for a tick already emitted is ignored.
  a.add_state(state(2, 0, 0.0, Vec3::Zero(), Vec3::Zero()));
  EXPECT_TRUE(a.take_ready().empty());
  EXPECT_EQ(a.pending(), 0u);
}

TEST(SampleAssembler, WithoutGroundTruthItSwitchesToEstimatesAfterTheWait) {
  cm::SampleAssembler a({1}, cm::PositionSource::kAuto, 0.1);
  for (int k = 0; k < 6; ++k) {  // stamps 0 .. 0.0833 s: still waiting
    a.add_state(state(1, 7 * k, k / 60.0, {0.1 * k, 0, 1}, Vec3::Zero()));
    EXPECT_TRUE(a.take_ready().empty()) << k;
  }
  EXPECT_EQ(a.source(), cm::PositionSource::kAuto);
  a.add_state(state(1, 42, 0.1, {0.6, 0, 1}, Vec3::Zero()));
  EXPECT_EQ(a.source(), cm::PositionSource::kEstimate);
  const auto s = a.take_ready();
  ASSERT_EQ(s.size(), 7u);  // everything buffered, in tick order
  for (std::size_t k = 0; k < s.size(); ++k) {
    EXPECT_EQ(s[k].tick, 7 * k);
    EXPECT_NEAR(s[k].agents.at(1).position_m.x(), 0.1 * static_cast<double>(k), 1e-12);
    EXPECT_FALSE(s[k].agents.at(1).truth_m.has_value());
  }
  a.add_truth(truth(49, 0.12, {1}));  // too late: ignored
  EXPECT_EQ(a.source(), cm::PositionSource::kEstimate);
  EXPECT_FALSE(a.truth_seen());
  EXPECT_EQ(a.pending(), 0u);
}

TEST(SampleAssembler, TruthModeWaitsForeverAndEstimateModeNeverWaits) {
  cm::SampleAssembler t({1}, cm::PositionSource::kTruth, 0.1);
  for (int k = 0; k < 20; ++k) t.add_state(state(1, k, k * 0.1, Vec3::Zero(), Vec3::Zero()));
  EXPECT_TRUE(t.take_ready().empty());
  EXPECT_EQ(t.source(), cm::PositionSource::kTruth);
  EXPECT_EQ(t.pending(), 20u);

  cm::SampleAssembler e({1}, cm::PositionSource::kEstimate);
  e.add_truth(truth(0, 0.0, {1}));
  e.add_state(state(1, 0, 0.0, {3, 4, 5}, Vec3::Zero()));
  const auto s = e.take_ready();
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].agents.at(1).position_m, Vec3(3, 4, 5));
  EXPECT_FALSE(e.truth_seen());
}

TEST(SampleAssembler, ForeignIdsAndBoundedMemory) {
  cm::SampleAssembler a({1, 2}, cm::PositionSource::kTruth);
  a.add_state(state(99, 0, 0.0, Vec3::Zero(), Vec3::Zero()));
  EXPECT_EQ(a.pending(), 0u);
  EXPECT_TRUE(a.take_ready().empty());
  // Agent 2 is silent: ticks pile up to the cap, then the oldest go.
  const std::size_t n = cm::SampleAssembler::kMaxPending + 10;
  for (std::size_t k = 0; k < n; ++k) {
    a.add_truth(truth(k, 0.0025 * static_cast<double>(k), {1, 2}));
    a.add_state(state(1, k, 0.0025 * static_cast<double>(k), Vec3::Zero(), Vec3::Zero()));
  }
  EXPECT_EQ(a.pending(), cm::SampleAssembler::kMaxPending);
  EXPECT_EQ(a.dropped(), 10u);
}

TEST(SampleAssembler, KeepsTheLatestTruthForContactsAndCrashes) {
  cm::SampleAssembler a({1}, cm::PositionSource::kAuto);
  auto f = truth(3, 0.0075, {1});
  f.contacts = 2;
  f.crashed = {1};
  a.add_truth(f);
  ASSERT_TRUE(a.latest_truth().has_value());
  EXPECT_EQ(a.latest_truth()->contacts, 2u);
  EXPECT_EQ(a.latest_truth()->crashed.count(1), 1u);
}
