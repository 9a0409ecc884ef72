#include "continuum/fault_schedule.hpp"

#include <gtest/gtest.h>

namespace continuum {
namespace {

TEST(ParseFault, ReadsEveryKind) {
  const Fault k = parse_fault("kill@10.42:5");
  EXPECT_EQ(k.kind, FaultKind::kKill);
  EXPECT_DOUBLE_EQ(k.at_s, 10.42);
  EXPECT_EQ(k.agent, 5);
  EXPECT_EQ(parse_fault("stop@8:3").kind, FaultKind::kStop);
  EXPECT_EQ(parse_fault("mocap-loss@10:2").kind, FaultKind::kMocapLoss);
  EXPECT_EQ(parse_fault("link-cut@9:4").kind, FaultKind::kLinkCut);
  const Fault s = parse_fault("sim-kill@14");
  EXPECT_EQ(s.kind, FaultKind::kSimKill);
  EXPECT_EQ(s.agent, 0);
  EXPECT_DOUBLE_EQ(parse_fault("kill@0:1").at_s, 0.0);
}

TEST(ParseFault, SpecRoundTrips) {
  for (const char* spec : {"kill@10.42:5", "sim-kill@14", "link-cut@0.1:12"})
    EXPECT_EQ(to_spec(parse_fault(spec)).substr(0, 4), std::string(spec).substr(0, 4));
  const Fault f = parse_fault("kill@10.42:5");
  const Fault g = parse_fault(to_spec(f));
  EXPECT_EQ(g.kind, f.kind);
  EXPECT_EQ(g.at_s, f.at_s);
  EXPECT_EQ(g.agent, f.agent);
}

TEST(ParseFault, RefusesBadSpecsNamingThem) {
  for (const char* spec : {"", "kill", "kill@", "kill@x:1", "kill@-1:2", "kill@inf:2", "kill@nan:2",
                           "kill@3", "kill@3:", "kill@3:0", "kill@3:-4", "kill@3:2x", "explode@3:1",
                           "sim-kill@3:1", "KILL@3:1", "kill@3:1:2"}) {
    try {
      parse_fault(spec);
      ADD_FAILURE() << spec << " was accepted";
    } catch (const FaultSpecError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("--fault ") + spec + ":"), std::string::npos)
          << e.what();
    }
  }
}

TEST(CheckFaults, NamesAgentsTheTeamLacksAndDoubleKills) {
  const std::vector<int> ids{1, 2, 3};
  EXPECT_EQ(check_faults({parse_fault("kill@1:2"), parse_fault("mocap-loss@2:2")}, ids), "");
  EXPECT_NE(check_faults({parse_fault("kill@1:7")}, ids).find("no agent 7"), std::string::npos);
  EXPECT_NE(check_faults({parse_fault("kill@1:2"), parse_fault("stop@2:2")}, ids).find("twice"),
            std::string::npos);
  EXPECT_NE(check_faults({parse_fault("sim-kill@1"), parse_fault("sim-kill@2")}, ids), "");
  EXPECT_NE(check_faults({parse_fault("link-cut@1:1"), parse_fault("link-cut@2:1")}, ids), "");
}

TEST(FaultHold, HoldsInLockstepUntilTheLauncherActs) {
  FaultHold h({parse_fault("kill@10:5")}, TimeMode::kLockstep, 10.0);
  EXPECT_TRUE(h.due(9.9975, 100.0).empty());
  EXPECT_EQ(h.state(100.0), FaultHold::State::kFree);
  const auto due = h.due(10.0, 100.0);
  ASSERT_EQ(due.size(), 1u);
  EXPECT_EQ(due[0].seq, 1u);
  EXPECT_EQ(due[0].fault.agent, 5);
  EXPECT_EQ(h.state(105.0), FaultHold::State::kHeld);
  EXPECT_FALSE(h.acked(2));  // not a fault of this schedule
  EXPECT_EQ(h.state(105.0), FaultHold::State::kHeld);
  EXPECT_TRUE(h.acked(1));
  EXPECT_EQ(h.state(105.0), FaultHold::State::kFree);
  EXPECT_FALSE(h.acked(1));                    // a second word changes nothing
  EXPECT_TRUE(h.due(10.0025, 106.0).empty());  // each fault falls due once
}

TEST(FaultHold, TimesOutWithoutTheLaunchersWord) {
  FaultHold h({parse_fault("stop@1:2")}, TimeMode::kLockstep, 2.0);
  h.due(1.0, 50.0);
  EXPECT_EQ(h.state(52.0), FaultHold::State::kHeld);
  EXPECT_EQ(h.state(52.1), FaultHold::State::kTimedOut);
  EXPECT_DOUBLE_EQ(h.hold_until_s(), 52.0);
}

TEST(FaultHold, NeverHoldsInRealTimeNorForFaultsNobodyActsOn) {
  FaultHold rt({parse_fault("kill@1:2")}, TimeMode::kRealtime, 2.0);
  EXPECT_EQ(rt.due(1.5, 0.0).size(), 1u);
  EXPECT_EQ(rt.state(0.0), FaultHold::State::kFree);
  FaultHold ls({parse_fault("mocap-loss@1:2"), parse_fault("link-cut@1:3")}, TimeMode::kLockstep,
               2.0);
  EXPECT_EQ(ls.due(1.0, 0.0).size(), 2u);
  EXPECT_EQ(ls.state(0.0), FaultHold::State::kFree);
}

TEST(FaultHold, NumbersFaultsInTheOrderTheyFallAndHoldsForAllDueAtOnce) {
  FaultHold h({parse_fault("kill@3:1"), parse_fault("stop@2:2"), parse_fault("kill@2:3")},
              TimeMode::kLockstep, 5.0);
  EXPECT_EQ(h.faults()[0].agent, 2);  // by time, then as given
  EXPECT_EQ(h.faults()[1].agent, 3);
  const auto due = h.due(2.5, 0.0);
  ASSERT_EQ(due.size(), 2u);
  EXPECT_EQ(due[0].seq, 1u);
  EXPECT_EQ(due[1].seq, 2u);
  EXPECT_FALSE(h.acked(1));  // still waiting for 2
  EXPECT_EQ(h.state(1.0), FaultHold::State::kHeld);
  EXPECT_TRUE(h.acked(2));
  EXPECT_EQ(h.state(1.0), FaultHold::State::kFree);
  const auto later = h.due(3.0, 1.0);
  ASSERT_EQ(later.size(), 1u);
  EXPECT_EQ(later[0].seq, 3u);
}

TEST(FaultHold, RefusesANonPositiveTimeout) {
  EXPECT_THROW(FaultHold({}, TimeMode::kLockstep, 0.0), std::invalid_argument);
}

}  // namespace
}  // namespace continuum
