// The paper's five-quadrotor team (config/five_agent.yaml) on the simulator,
// followers in local mode: each follower's setpoint is the weighted sum of
// its in-neighbours' published states.
#include <gtest/gtest.h>

#include <cstdio>
#include <map>

#include "closed_loop.hpp"
#include "gains.hpp"

using namespace continuum;
using agent::eval::ClosedLoop;
using agent::eval::DeviationStats;

namespace {

TeamConfig five_local() {
  TeamConfig cfg = load_team_config(std::string(CONTINUUM_SOURCE_DIR) + "/config/five_agent.yaml",
                                    {"team.follower_mode=local"});
  return cfg;
}

void take_off_and_sync(ClosedLoop& cl, double t0_s) {
  cl.for_each([&](agent::FlightStack& s) {
    s.start_mission(t0_s);
    s.takeoff();
  });
}

}  // namespace

// With the tighter cascade the local law itself is what is measured: with
// ArduCopter's lagging defaults the followers' global deviation compounds past
// delta even in still air (the paper's local-communication finding).
TEST(ClosedLoopTeam, LocalFollowersFlyTheDeformation) {
  TeamConfig cfg = five_local();
  cfg.control = test::with_feed_forward_gains(cfg.control);
  ClosedLoop cl(cfg);
  cl.run_until(0.5);
  const double t0 = 8.0;
  take_off_and_sync(cl, t0);
  const double dur = cl.stack(1).guidance().plan_duration_s();
  std::map<int, DeviationStats> local, global;
  cl.run_until(
      t0 + dur, [] { return false; },
      [&] {
        cl.for_each([&](agent::FlightStack& s) {
          const agent::AgentStatus& st = s.status();
          if (st.mode != FlightMode::kMission || st.plan_time_s < 0.0) return;
          const Vec3 r = cl.world().truth(s.id()).position_m;
          local[s.id()].add((r - st.desired_position_m).head<2>().norm());
          global[s.id()].add((r - st.global_desired_m).head<2>().norm());
          EXPECT_FALSE(st.using_fallback) << s.id();
        });
      });
  for (const auto& [id, d] : local) {
    std::printf("agent %d: local deviation mean %.2f max %.2f cm, global mean %.2f max %.2f cm\n",
                id, 100 * d.mean_m(), 100 * d.max_m, 100 * global[id].mean_m(),
                100 * global[id].max_m);
    EXPECT_LT(d.mean_m(), 0.04) << id;
    EXPECT_LT(d.max_m, 0.10) << id;
    EXPECT_LT(global[id].max_m, cfg.team.delta_m) << id;
    EXPECT_EQ(cl.stack(id).status().stale_neighbor_events, 0u) << id;
  }
  EXPECT_TRUE(cl.world().contacts().empty());
  // Leaders: local and global desired positions coincide.
  for (int id : {1, 2, 3})
    EXPECT_LT(
        (cl.stack(id).status().desired_position_m - cl.stack(id).status().global_desired_m).norm(),
        1e-12);
}

TEST(ClosedLoopTeam, SilentNeighbourMakesTheFollowerFlyItsGlobalPosition) {
  const TeamConfig cfg = five_local();
  ClosedLoop cl(cfg);
  cl.run_until(0.5);
  const double t0 = 8.0;
  take_off_and_sync(cl, t0);
  agent::FlightStack& f4 = cl.stack(4);
  cl.run_until(t0 + 2.0);
  EXPECT_FALSE(f4.status().using_fallback);
  EXPECT_EQ(f4.status().stale_neighbor_events, 0u);

  // Follower 5's states stop reaching follower 4.
  cl.link = [](int from, int to) { return !(from == 5 && to == 4); };
  const double t_cut = cl.time_s();
  double fallback_from = -1.0;
  cl.run_until(
      t0 + 5.0, [] { return false; },
      [&] {
        const agent::AgentStatus& st = f4.status();
        if (st.using_fallback && fallback_from < 0) fallback_from = cl.time_s();
        if (st.using_fallback) {
          EXPECT_LT((st.desired_position_m - st.global_desired_m).norm(), 1e-12);
        }
      });
  ASSERT_GT(fallback_from, 0.0);
  // Stale once older than the timeout: not before, and within a tick after.
  EXPECT_GT(fallback_from - t_cut, cfg.control.neighbor_timeout_s - 1e-9);
  EXPECT_LT(fallback_from - t_cut, cfg.control.neighbor_timeout_s + 0.01);
  EXPECT_TRUE(f4.status().using_fallback);
  EXPECT_EQ(f4.status().stale_neighbor_events, 1u);
  EXPECT_EQ(cl.stack(5).status().stale_neighbor_events, 0u);

  // The link comes back: local again, no new event.
  cl.link = [](int, int) { return true; };
  cl.run_until(cl.time_s() + 0.1);
  EXPECT_FALSE(f4.status().using_fallback);
  EXPECT_EQ(f4.status().stale_neighbor_events, 1u);
  EXPECT_TRUE(cl.world().contacts().empty());
}

// abort_plan (a lost leader): every vehicle freezes the plan where it is,
// holds that formation at rest for kAbortHold_s, then lands in place; landed
// after an abort counts as done.
TEST(ClosedLoopTeam, AbortedPlanHoldsTheFormationAndLandsTogether) {
  const TeamConfig cfg = five_local();
  ClosedLoop cl(cfg);
  cl.run_until(0.5);
  const double t0 = 8.0;
  take_off_and_sync(cl, t0);
  cl.run_until(t0 + 5.0);  // mid-plan, the formation moving
  std::map<int, Vec3> frozen;
  cl.for_each([&](agent::FlightStack& s) {
    s.abort_plan();
    frozen[s.id()] = s.status().global_desired_m;
  });
  const double t_abort = cl.time_s();
  double worst_hold_m = 0.0;
  std::map<int, double> land_at;
  const bool all_down = cl.run_until(
      t_abort + 30.0,
      [&] {
        bool done = true;
        cl.for_each([&](agent::FlightStack& s) { done = done && s.mission_complete(); });
        return done;
      },
      [&] {
        cl.for_each([&](agent::FlightStack& s) {
          if (s.mode() == FlightMode::kLand && !land_at.count(s.id()))
            land_at[s.id()] = cl.time_s();
          // While holding (after a settling second), each vehicle stays by its frozen position.
          if (s.mode() == FlightMode::kMission && cl.time_s() > t_abort + 0.5)
            worst_hold_m =
                std::max(worst_hold_m,
                         (cl.world().truth(s.id()).position_m - frozen[s.id()]).head<2>().norm());
        });
      });
  ASSERT_TRUE(all_down);
  std::printf("abort: worst horizontal distance from the frozen formation while holding %.3f m\n",
              worst_hold_m);
  EXPECT_LT(worst_hold_m, cfg.team.delta_m);
  ASSERT_EQ(land_at.size(), 5u);
  for (const auto& [id, t] : land_at) {
    EXPECT_NEAR(t - t_abort, agent::FlightStack::kAbortHold_s, 0.01) << id;
    EXPECT_LT((cl.world().truth(id).position_m - frozen[id]).head<2>().norm(), cfg.team.delta_m)
        << id;
    EXPECT_FALSE(cl.world().truth(id).crashed) << id;
  }
  EXPECT_TRUE(cl.world().contacts().empty());
}
