// Evaluator and MissionPhase on the fixture team, against hand-computed margins.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "continuum/local_comm.hpp"
#include "continuum/monitor/evaluator.hpp"
#include "continuum/monitor/report.hpp"
#include "continuum/safety.hpp"
#include "fixture.hpp"

namespace cm = continuum::monitor;
using cm::testing::agent_at;
using continuum::FlightMode;
using continuum::Vec3;

namespace {

constexpr double kTol = 1e-9;

// Every agent at its reference position (z = altitude), tracking it.
cm::Sample at_reference(const continuum::TeamConfig& cfg, double t = 0.0) {
  cm::Sample s;
  s.tick = 0;
  s.time_s = t;
  for (const auto& a : cfg.agents) {
    const Vec3 r(a.position_m(0), a.position_m(1), cfg.team.altitude_m);
    s.agents[a.id] = agent_at(r, r);
  }
  return s;
}

const cm::AgentResult& of(const cm::Evaluation& e, int id) {
  for (const auto& a : e.agents)
    if (a.id == id) return a;
  throw std::out_of_range("no agent");
}

}  // namespace

TEST(Evaluator, TeamFacts) {
  const auto cfg = cm::testing::team_config();
  const cm::Evaluator ev(cfg);
  EXPECT_EQ(ev.ids(), (std::vector<int>{1, 2, 3, 4}));
  EXPECT_TRUE(ev.is_leader(3));
  EXPECT_FALSE(ev.is_leader(4));
  for (cm::Constraint c : cm::kConstraints)
    EXPECT_EQ(ev.applicable(c), c != cm::Constraint::kObstacle) << cm::to_string(c);
  EXPECT_DOUBLE_EQ(ev.D_l_m(), 0.68);
  EXPECT_DOUBLE_EQ(ev.lambda_min(), continuum::theorem1(*ev.formation(), 0.28, 0.4).lambda_min);
  EXPECT_DOUBLE_EQ(ev.plan_duration_s(), 3.0);
  ASSERT_EQ(ev.phases().size(), 2u);
  EXPECT_EQ(ev.phases()[0].name(), "segment 1 (0->1)");
  EXPECT_EQ(ev.phases()[1].name(), "hold 1");
  EXPECT_DOUBLE_EQ(ev.phases()[0].start_s, 0.0);
  EXPECT_DOUBLE_EQ(ev.phases()[0].end_s, 2.0);
  EXPECT_DOUBLE_EQ(ev.phases()[1].end_s, 3.0);
}

TEST(Evaluator, PhaseIndexAgreesWithThePlansSegments) {
  const cm::Evaluator ev(cm::testing::team_config());
  EXPECT_EQ(ev.phase_index(-0.01), -1);
  EXPECT_EQ(ev.phase_index(0.0), 0);
  EXPECT_EQ(ev.phase_index(1.99), 0);
  EXPECT_EQ(ev.phase_index(2.0), 1);
  EXPECT_EQ(ev.phase_index(3.0), 1);
  EXPECT_EQ(ev.phase_index(3.01), -1);
  for (double tau = 0.0; tau <= 3.0; tau += 0.05) {
    const int i = ev.phase_index(tau);
    ASSERT_GE(i, 0);
    const bool motion =
        ev.phases()[static_cast<std::size_t>(i)].kind == cm::PlanPhase::Kind::kMotion;
    EXPECT_EQ(motion, ev.plan().segment_index(tau) >= 1) << "tau " << tau;
  }
}

TEST(Evaluator, AtTheReferenceEveryMarginIsHandComputed) {
  const auto cfg = cm::testing::team_config();
  const cm::Evaluator ev(cfg);
  const cm::Evaluation e = ev.evaluate(at_reference(cfg), 0.0);
  EXPECT_EQ(e.phase, 0);
  EXPECT_NEAR(e.min_singular_value, 1.0, kTol);
  // Follower (1, 1): 1 m inside every edge of the actual leading triangle.
  EXPECT_NEAR(of(e, 4).containment_distance_m, 1.0, kTol);
  EXPECT_NEAR(of(e, 4).containment_margin_m, 0.72, kTol);
  // Leaders at their vertices: D_l from the bounding triangle.
  for (int id : {1, 2, 3}) EXPECT_NEAR(of(e, id).containment_margin_m, 0.68, kTol) << id;
  // Nearest neighbours: 1-4 sqrt 2, 2-4 sqrt 10, 3-4 sqrt 5.
  EXPECT_EQ(of(e, 1).nearest_id, 4);
  EXPECT_NEAR(of(e, 1).nearest_m, std::sqrt(2.0), kTol);
  EXPECT_NEAR(of(e, 2).nearest_m, std::sqrt(10.0), kTol);
  EXPECT_NEAR(of(e, 3).nearest_m, std::sqrt(5.0), kTol);
  EXPECT_EQ(of(e, 4).nearest_id, 1);
  EXPECT_NEAR(of(e, 4).collision_margin_m, std::sqrt(2.0) - 0.56, kTol);
  for (const auto& a : e.agents) {
    EXPECT_NEAR(a.local_deviation_m, 0.0, kTol);
    EXPECT_NEAR(a.global_deviation_m, 0.0, kTol);
    EXPECT_NEAR(a.global_margin_m, 0.4, kTol);
    EXPECT_NEAR(a.global_desired_m.z(), 1.5, kTol);
    EXPECT_NEAR(a.reported_global_error_m, 0.0, kTol);
  }
}

TEST(Evaluator, MidSegmentTheDesiredTriangleHasMovedHalfway) {
  // tau = 1: the quintic is at s = 1/2, the plan shifted by (0.5, 0). The
  // agents stayed at the reference.
  const auto cfg = cm::testing::team_config();
  const cm::Evaluator ev(cfg);
  const cm::Evaluation e = ev.evaluate(at_reference(cfg, 1.0), 1.0);
  for (const auto& a : e.agents) {
    EXPECT_NEAR(a.global_desired_m.x() - cfg.agent(a.id).position_m(0), 0.5, kTol);
    EXPECT_NEAR(a.global_deviation_m, 0.5, kTol);
    EXPECT_NEAR(a.global_margin_m, -0.1, kTol);
    EXPECT_NEAR(a.local_margin_m, 0.4, kTol);  // still on its own r_i,d
  }
  // Bounding triangle of the shifted one: x = -0.18, y = -0.68, 3x + 4y = 15.9.
  EXPECT_NEAR(of(e, 1).containment_margin_m, 0.18, kTol);
  EXPECT_NEAR(of(e, 2).containment_margin_m, 0.68, kTol);
  EXPECT_NEAR(of(e, 3).containment_margin_m, 0.18, kTol);
  // The follower is judged against the *actual* leaders, which did not move.
  EXPECT_NEAR(of(e, 4).containment_margin_m, 0.72, kTol);
}

TEST(Evaluator, FollowerOutsideAndLeadersOutsideTheBoundingTriangle) {
  const auto cfg = cm::testing::team_config();
  const cm::Evaluator ev(cfg);
  cm::Sample s = at_reference(cfg);
  s.agents[4].position_m = {2.0, -0.5, 1.5};  // 0.5 m below the edge y = 0
  s.agents[1].position_m = {-1.0, 0.0, 1.5};  // 0.32 m beyond x = -0.68
  const cm::Evaluation e = ev.evaluate(s, 0.0);
  // The actual leading triangle is now (-1, 0), (4, 0), (0, 3): the follower is
  // still 0.5 m below y = 0.
  EXPECT_NEAR(of(e, 4).containment_distance_m, -0.5, kTol);
  EXPECT_NEAR(of(e, 4).containment_margin_m, -0.78, kTol);
  EXPECT_NEAR(of(e, 1).containment_margin_m, -0.32, kTol);
  EXPECT_NEAR(of(e, 1).global_deviation_m, 1.0, kTol);
  EXPECT_NEAR(of(e, 1).local_deviation_m, 1.0, kTol);
}

TEST(Evaluator, WithoutPlanTimeOnlyThePlanFreeMarginsExist) {
  const auto cfg = cm::testing::team_config();
  const cm::Evaluator ev(cfg);
  const cm::Evaluation e = ev.evaluate(at_reference(cfg), std::nullopt);
  EXPECT_TRUE(std::isnan(e.plan_time_s));
  EXPECT_EQ(e.phase, -1);
  EXPECT_TRUE(std::isnan(of(e, 1).containment_margin_m));
  EXPECT_NEAR(of(e, 4).containment_margin_m, 0.72, kTol);
  EXPECT_TRUE(std::isnan(of(e, 4).global_margin_m));
  EXPECT_NEAR(of(e, 4).local_margin_m, 0.4, kTol);
  EXPECT_FALSE(std::isnan(of(e, 2).collision_margin_m));
}

TEST(Evaluator, RejectsASampleWithoutEveryAgent) {
  const auto cfg = cm::testing::team_config();
  const cm::Evaluator ev(cfg);
  cm::Sample s = at_reference(cfg);
  s.agents.erase(3);
  EXPECT_THROW(ev.evaluate(s, 0.0), std::invalid_argument);
}

TEST(Evaluator, SingleVehicleHasOnlyDeviations) {
  const auto cfg = cm::testing::team_config(cm::testing::kSingleYaml);
  const cm::Evaluator ev(cfg);
  EXPECT_FALSE(ev.applicable(cm::Constraint::kContainment));
  EXPECT_FALSE(ev.applicable(cm::Constraint::kCollision));
  EXPECT_TRUE(ev.applicable(cm::Constraint::kLocalDeviation));
  EXPECT_TRUE(ev.applicable(cm::Constraint::kGlobalDeviation));
  EXPECT_TRUE(std::isnan(ev.lambda_min()));
  cm::Sample s;
  s.time_s = 1.0;
  s.agents[7] = agent_at({0.5, 0.3, 1.5}, {0.5, 0.0, 1.5});
  const cm::Evaluation e = ev.evaluate(s, 1.0);  // mid-segment: plan at (0.5, 0)
  ASSERT_EQ(e.agents.size(), 1u);
  const auto& a = e.agents[0];
  EXPECT_NEAR(a.global_desired_m.x(), 0.5, kTol);
  EXPECT_NEAR(a.global_desired_m.z(), 1.5, kTol);
  EXPECT_NEAR(a.global_deviation_m, 0.3, kTol);
  EXPECT_NEAR(a.local_deviation_m, 0.3, kTol);
  EXPECT_TRUE(std::isnan(a.containment_margin_m));
  EXPECT_TRUE(std::isnan(a.collision_margin_m));
  EXPECT_TRUE(std::isnan(e.min_singular_value));
}

TEST(MissionPhase, JudgesPlanTimeFromZeroToTheEnd) {
  const auto cfg = cm::testing::team_config();
  cm::MissionPhase ph(3.0);
  cm::Sample s = at_reference(cfg, 10.0);
  EXPECT_FALSE(ph.plan_time(10.0).has_value());
  EXPECT_FALSE(ph.judge(s));
  ph.command(10.0, false);
  EXPECT_DOUBLE_EQ(*ph.plan_time(12.5), 2.5);
  s.time_s = 9.99;
  EXPECT_FALSE(ph.judge(s));
  for (double t : {10.0, 11.0, 13.0}) {
    s.time_s = t;
    EXPECT_TRUE(ph.judge(s)) << t;
  }
  s.time_s = 13.01;
  EXPECT_FALSE(ph.judge(s));
}

TEST(MissionPhase, UnorderedLandingStaysJudgedOrderedLandingEndsIt) {
  const auto cfg = cm::testing::team_config();
  cm::MissionPhase ph(3.0);
  ph.command(0.0, false);
  cm::Sample s = at_reference(cfg, 1.0);
  s.agents[2].mode = FlightMode::kLand;
  EXPECT_TRUE(ph.judge(s));  // nobody ordered it: its departure must be judged
  ph.command(0.0, true);
  s.time_s = 1.5;
  EXPECT_FALSE(ph.judge(s));
  ASSERT_TRUE(ph.cut_at_plan_time_s().has_value());
  EXPECT_DOUBLE_EQ(*ph.cut_at_plan_time_s(), 1.5);
  s.agents[2].mode = FlightMode::kMission;
  s.time_s = 2.0;
  EXPECT_FALSE(ph.judge(s));  // cut for good
}

// The fixture team beside two obstacles: a box right of leader 2 (4, 0) and a
// triangle above leader 3 (0, 3).
constexpr const char* kObstacles = R"(
obstacles:
  - {name: box, box: {min: [5.0, -1.0], max: [6.0, 4.0]}}
  - {name: roof, polygon: [[-1.0, 4.0], [1.0, 4.0], [0.0, 5.0]]}
)";

TEST(Evaluator, ObstacleMarginIsTheBallsClearanceFromTheNearestObstacle) {
  const auto cfg =
      cm::testing::team_config((std::string(cm::testing::kTeamYaml) + kObstacles).c_str());
  const cm::Evaluator ev(cfg);
  EXPECT_TRUE(ev.applicable(cm::Constraint::kObstacle));
  cm::Sample s = at_reference(cfg);
  // Leader 2 0.5 m inside the box: its ball overlaps by 0.5 + epsilon.
  s.agents[2] = agent_at(Vec3(5.5, 0.0, 1.5), Vec3(4.0, 0.0, 1.5));
  const cm::Evaluation e = ev.evaluate(s, 0.0);
  // Leader 1 (0, 0): the box's face x = 5 is 5 m away, the roof's base 4 m.
  EXPECT_EQ(cm::obstacle_clearance(cfg.obstacles, Eigen::Vector2d(0, 0), 0.28).index, 1);
  EXPECT_NEAR(of(e, 1).obstacle_margin_m, 4.0 - 0.28, kTol);
  EXPECT_EQ(cm::obstacle_clearance(cfg.obstacles, Eigen::Vector2d(5.5, 0), 0.28).index, 0);
  EXPECT_NEAR(of(e, 2).obstacle_margin_m, -0.5 - 0.28, kTol);
  EXPECT_NEAR(of(e, 2).margin(cm::Constraint::kObstacle), -0.78, kTol);
  // Leader 3 (0, 3) is 1 m below the roof; the altitude plays no part.
  EXPECT_NEAR(of(e, 3).obstacle_margin_m, 1.0 - 0.28, kTol);
  // Follower 4 (1, 1): the roof's corner (1, 4) is 3 m away, the box 4 m.
  EXPECT_NEAR(of(e, 4).obstacle_margin_m, 3.0 - 0.28, kTol);
  // Without plan time too: obstacles need no plan.
  EXPECT_NEAR(of(ev.evaluate(s, std::nullopt), 2).obstacle_margin_m, -0.78, kTol);
}

TEST(Evaluator, ObstacleClearanceIn3DIsFromTheBox) {
  const std::vector<continuum::Obstacle> obstacles{
      {"block", continuum::box(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(1, 1, 1))}};
  EXPECT_NEAR(cm::obstacle_clearance(obstacles, Eigen::Vector3d(0.5, 0.5, 3.0), 0.28).margin_m,
              2.0 - 0.28, kTol);
  EXPECT_NEAR(cm::obstacle_clearance(obstacles, Eigen::Vector3d(0.5, 0.5, 0.9), 0.28).margin_m,
              -0.1 - 0.28, kTol);
  const cm::ObstacleClearance none = cm::obstacle_clearance({}, Eigen::Vector3d::Zero(), 0.28);
  EXPECT_EQ(none.index, -1);
  EXPECT_TRUE(std::isinf(none.margin_m));
}

namespace {
continuum::TeamConfig config_file(const std::string& name) {
  return continuum::load_team_config(std::string(CONTINUUM_SOURCE_DIR) + "/config/" + name);
}
}  // namespace

// The pre-flight verdict of a local-mode team is continuum-plan check's: Theorem 1
// with every agent's propagated bound A_i delta_l, not with delta.
TEST(EvaluatorPreflight, LocalTeamWhoseBoundFitsIsJudgedWithThePropagatedBound) {
  const cm::Evaluator ev(config_file("team12_local.yaml"));
  ASSERT_TRUE(ev.local_bound());
  EXPECT_DOUBLE_EQ(ev.delta_local_m(), 0.4);
  EXPECT_DOUBLE_EQ(ev.lambda_min(),
                   continuum::local_theorem1(*ev.formation(), 0.28, 0.4).lambda_min);
  EXPECT_TRUE(ev.plan_satisfies_theorem1());
  const std::string line = cm::preflight_line(ev);
  EXPECT_NE(line.find("local mode"), std::string::npos) << line;
  EXPECT_NE(line.find("delta_local 0.4000 m"), std::string::npos) << line;
  EXPECT_NE(line.find(": satisfied"), std::string::npos) << line;
}

TEST(EvaluatorPreflight, PapersLocalFlightIsUnsafeInLocalMode) {
  // delta 0.40 m fits Theorem 1 for the paper's plan (lambda_min 0.7872 <= 0.788);
  // the propagated bound (A = 2 + 1/sqrt 3) needs 1.9807: the reference itself fails.
  const cm::Evaluator ev(config_file("five_agent_local_wind.yaml"));
  ASSERT_TRUE(ev.local_bound());
  EXPECT_NEAR(ev.lambda_min(), 1.9807, 1e-4);
  EXPECT_LT(continuum::theorem1(*ev.formation(), 0.28, 0.4).lambda_min,
            ev.planned_min_singular_value());
  EXPECT_FALSE(ev.plan_satisfies_theorem1());
  const std::string line = cm::preflight_line(ev);
  EXPECT_NE(line.find("UNSAFE IN LOCAL MODE"), std::string::npos) << line;
}

TEST(EvaluatorPreflight, GlobalTeamsVerdictIsThePapers) {
  const cm::Evaluator ev(config_file("five_agent.yaml"));
  EXPECT_FALSE(ev.local_bound());
  EXPECT_DOUBLE_EQ(ev.lambda_min(), continuum::theorem1(*ev.formation(), 0.28, 0.4).lambda_min);
  EXPECT_TRUE(ev.plan_satisfies_theorem1());
  const std::string line = cm::preflight_line(ev);
  EXPECT_NE(line.find("(delta 0.4000 m)"), std::string::npos) << line;
  EXPECT_NE(line.find(": satisfied"), std::string::npos) << line;
  EXPECT_EQ(cm::preflight_line(cm::Evaluator(config_file("single_square.yaml"))), "");
}
