// The team configuration loader on good input: the paper's configs, transform
// waypoints, overrides, fingerprints, and robustness against garbage.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <random>
#include <sstream>

#include "continuum/config.hpp"
#include "continuum/formation.hpp"
#include "continuum/safety.hpp"
#include "continuum/trajectory.hpp"

namespace {

using continuum::load_team_config;
using continuum::parse_team_config;
using continuum::TeamConfig;
using continuum::yaml::ConfigError;
using continuum::yaml::load_string;

const std::string kFiveAgent = std::string(CONTINUUM_SOURCE_DIR) + "/config/five_agent.yaml";
const std::string kSingle = std::string(CONTINUUM_SOURCE_DIR) + "/config/single_square.yaml";

std::string read(const std::string& file) {
  std::ifstream in(file);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TeamConfig parse(const std::string& text, const std::vector<std::string>& overrides = {}) {
  return parse_team_config(load_string(text, "t.yaml", overrides));
}

// A small team with easy numbers: leaders at (0,0), (3,0), (0,3), centroid (1,1).
const char* kSmall = R"(team: {dimension: 2, epsilon: 0.1, delta: 0.1, altitude: 1.0}
agents:
  - {id: 1, role: leader, position: [0.0, 0.0]}
  - {id: 2, role: leader, position: [3.0, 0.0]}
  - {id: 3, role: leader, position: [0.0, 3.0]}
  - {id: 4, role: follower, position: [1.0, 1.0], neighbors: [1, 2, 3]}
plan:
  waypoints:
    - {scale: 1.0}
)";

std::string small_with(const std::string& waypoint) {
  return std::string(kSmall) + "    - " + waypoint + "\n";
}

TEST(TeamConfig, FiveAgentLoadsAsWritten) {
  const TeamConfig c = load_team_config(kFiveAgent);
  EXPECT_EQ(c.file, kFiveAgent);
  EXPECT_EQ(c.team.dimension, 2);
  EXPECT_DOUBLE_EQ(c.team.epsilon_m, 0.28);
  EXPECT_DOUBLE_EQ(c.team.delta_m, 0.40);
  EXPECT_DOUBLE_EQ(c.team.altitude_m, 1.5);
  EXPECT_EQ(c.team.follower_mode, continuum::FollowerMode::kGlobal);
  EXPECT_EQ(c.leader_ids(), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(c.follower_ids(), (std::vector<int>{4, 5}));
  EXPECT_EQ(c.agent(4).neighbors, (std::vector<int>{1, 3, 5}));
  EXPECT_EQ(c.agent(5).neighbors, (std::vector<int>{2, 3, 4}));
  EXPECT_TRUE(c.agent(1).neighbors.empty());
  EXPECT_THROW((void)c.agent(6), std::out_of_range);
  EXPECT_FALSE(c.single_vehicle());
  // Leaders: equilateral, edge 4.72 m.
  for (auto [a, b] : {std::pair{1, 2}, {1, 3}, {2, 3}})
    EXPECT_NEAR((c.agent(a).position_m - c.agent(b).position_m).norm(), 4.72, 5e-4);
  ASSERT_EQ(c.plan.waypoints.size(), 7u);
  EXPECT_DOUBLE_EQ(c.plan.segment_duration_s, 3.75);
  EXPECT_FALSE(c.plan.v_max_m_s.has_value());
  EXPECT_DOUBLE_EQ(c.plan.waypoints[0].duration_s, 0.0);
  for (std::size_t k = 1; k < c.plan.waypoints.size(); ++k)
    EXPECT_DOUBLE_EQ(c.plan.waypoints[k].duration_s, 3.75) << k;
  // Defaults of the sections left empty.
  EXPECT_DOUBLE_EQ(c.sim.physics_rate_hz, continuum::SimulationParams{}.physics_rate_hz);
  EXPECT_EQ(c.sim.seed, continuum::SimulationParams{}.seed);
}

TEST(TeamConfig, FiveAgentWeightsArePapers) {
  const TeamConfig c = load_team_config(kFiveAgent);
  const continuum::Formation f(c);
  const auto& w = f.weights();
  EXPECT_NEAR(w.at(4).at(1), 0.5, 5e-4);
  EXPECT_NEAR(w.at(4).at(3), 0.134, 5e-4);
  EXPECT_NEAR(w.at(4).at(5), 0.366, 5e-4);
  EXPECT_NEAR(w.at(5).at(2), 0.5, 5e-4);
  EXPECT_NEAR(w.at(5).at(3), 0.134, 5e-4);
  EXPECT_NEAR(w.at(5).at(4), 0.366, 5e-4);
}

TEST(TeamConfig, FiveAgentPoseTwoIsTheLambdaMinContraction) {
  const TeamConfig c = load_team_config(kFiveAgent);
  const continuum::Formation f(c);
  const auto t1 = continuum::theorem1(f, c.team.epsilon_m, c.team.delta_m);
  EXPECT_NEAR(t1.lambda_min, 0.787, 5e-4);
  const auto& p2 = c.plan.waypoints[1].leaders;
  const double edge = (p2.at(1) - p2.at(2)).norm();
  EXPECT_NEAR(edge, 3.72, 5e-3);
  // Rounded up, not down: the contracted pose still satisfies Theorem 1.
  EXPECT_GE(edge / 4.72, t1.lambda_min);
  // Poses 3-5 are pose 2 moved along a 1 m square.
  const Eigen::Vector2d d3 = c.plan.waypoints[2].leaders.at(1) - p2.at(1);
  const Eigen::Vector2d d4 = c.plan.waypoints[3].leaders.at(2) - p2.at(2);
  const Eigen::Vector2d d5 = c.plan.waypoints[4].leaders.at(3) - p2.at(3);
  EXPECT_NEAR((d3 - Eigen::Vector2d(1, 0)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((d4 - Eigen::Vector2d(1, 1)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((d5 - Eigen::Vector2d(0, 1)).norm(), 0.0, 1e-12);
  // Ends where it started.
  for (int id : {1, 2, 3})
    EXPECT_NEAR((c.plan.waypoints[6].leaders.at(id) - c.agent(id).position_m).norm(), 0.0, 1e-12);
}

TEST(TeamConfig, SingleSquareIsASingleVehicleSquare) {
  const TeamConfig c = load_team_config(kSingle);
  EXPECT_TRUE(c.single_vehicle());
  ASSERT_TRUE(c.plan.v_max_m_s.has_value());
  EXPECT_DOUBLE_EQ(*c.plan.v_max_m_s, 0.5);
  EXPECT_DOUBLE_EQ(c.plan.segment_duration_s, 3.75);
  ASSERT_EQ(c.plan.waypoints.size(), 5u);
  for (std::size_t k = 1; k < c.plan.waypoints.size(); ++k)
    EXPECT_NEAR((c.plan.waypoints[k].leaders.at(1) - c.plan.waypoints[k - 1].leaders.at(1)).norm(),
                1.0, 1e-12);
  const TeamConfig slow = load_team_config(kSingle, {"plan.v_max=0.25"});
  EXPECT_DOUBLE_EQ(*slow.plan.v_max_m_s, 0.25);
}

TEST(TeamConfig, TransformsComposeScaleShearRotateTranslate) {
  const TeamConfig c =
      parse(small_with("{scale: [2.0, 1.0], shear: 0.5, rotate: 90, translate: [1.0, 2.0]}"));
  const auto& wp = c.plan.waypoints[1].leaders;
  // About the centroid (1,1): leader 1 is at (-1,-1): scale (-2,-1), shear
  // (-2.5,-1), rotate 90 deg (1,-2.5), then back and translate: (3, 0.5).
  EXPECT_NEAR((wp.at(1) - Eigen::Vector2d(3.0, 0.5)).norm(), 0.0, 1e-12);
  // Leader 2 (2,-1): (4,-1) -> (3.5,-1) -> (1,3.5) -> (3, 6.5).
  EXPECT_NEAR((wp.at(2) - Eigen::Vector2d(3.0, 6.5)).norm(), 0.0, 1e-12);
  // Leader 3 (-1,2): (-2,2) -> (-1,2) -> (-2,-1) -> (0, 2).
  EXPECT_NEAR((wp.at(3) - Eigen::Vector2d(0.0, 2.0)).norm(), 0.0, 1e-12);
  // The composed Q is what core's affine solve recovers from the leaders.
  Eigen::MatrixXd P0(3, 2), P(3, 2);
  for (int k = 0; k < 3; ++k) {
    P0.row(k) = c.agent(k + 1).position_m.transpose();
    P.row(k) = wp.at(k + 1).transpose();
  }
  const Eigen::MatrixXd Q = continuum::affine_from_leaders(P0, P).Q;
  Eigen::Matrix2d expect;
  expect << 0, -1, 2, 0.5;  // R(90) * [[1, 0.5], [0, 1]] * diag(2, 1)
  EXPECT_NEAR((Q - expect).norm(), 0.0, 1e-12);
}

TEST(TeamConfig, ExplicitLeadersAndTimingAreKept) {
  const TeamConfig c =
      parse(small_with("{leaders: {3: [0, 2], 1: [0, 0], 2: [2, 0]}, duration: 5, hold: 1.5}"));
  const auto& wp = c.plan.waypoints[1];
  EXPECT_NEAR((wp.leaders.at(3) - Eigen::Vector2d(0, 2)).norm(), 0.0, 0.0);
  EXPECT_DOUBLE_EQ(wp.duration_s, 5.0);
  EXPECT_DOUBLE_EQ(wp.hold_s, 1.5);
  EXPECT_DOUBLE_EQ(c.plan.waypoints[0].hold_s, 0.0);
}

TEST(TeamConfig, RotationDoesNotCountAsReflection) {
  // 179 deg keeps det Q = 1; the straight-line motion there is for Theorem 1 to judge.
  EXPECT_NO_THROW(parse(small_with("{rotate: 179}")));
  EXPECT_THROW(parse(small_with("{scale: [1.0, -1.0]}")), ConfigError);
  EXPECT_THROW(parse(small_with("{scale: 0}")), ConfigError);
}

TEST(TeamConfig, FollowerModeLocalAndDefault) {
  EXPECT_EQ(parse(kSmall).team.follower_mode, continuum::FollowerMode::kGlobal);
  EXPECT_EQ(parse(kSmall, {"team.follower_mode=local"}).team.follower_mode,
            continuum::FollowerMode::kLocal);
}

TEST(TeamConfig, ThreeDimensionalTeamIsExpressible) {
  const TeamConfig c = parse(R"(team: {dimension: 3, epsilon: 0.28, delta: 0.40}
agents:
  - {id: 1, role: leader, position: [0.0, 0.0, 1.5]}
  - {id: 2, role: leader, position: [4.0, 0.0, 1.5]}
  - {id: 3, role: leader, position: [0.0, 4.0, 1.5]}
  - {id: 4, role: leader, position: [4.0, 4.0, 5.0]}
  - {id: 5, role: follower, position: [2.0, 2.0, 2.375], neighbors: [1, 2, 3, 4]}
plan:
  waypoints:
    - leaders: {1: [0, 0, 1.5], 2: [4, 0, 1.5], 3: [0, 4, 1.5], 4: [4, 4, 5]}
    - leaders: {1: [1, 0, 1.5], 2: [5, 0, 1.5], 3: [1, 4, 1.5], 4: [5, 4, 5]}
    - {scale: 0.9, rotate: {axis: [0, 0, 1], angle: 30}, translate: [0, 0, 0.5]}
)");
  EXPECT_DOUBLE_EQ(c.team.min_height_m, 0.5);  // the default
  // The axis-angle waypoint: Q = 0.9 R_z(30 deg) about the leaders' centroid.
  const continuum::Formation f0(c);
  const auto a = continuum::affine_from_leaders(f0.leading_simplex_reference(), [&] {
    Eigen::MatrixXd P(4, 3);
    for (int k = 0; k < 4; ++k) P.row(k) = c.plan.waypoints[2].leaders.at(k + 1).transpose();
    return P;
  }());
  const double r = 30.0 * std::numbers::pi / 180.0;
  EXPECT_NEAR(a.Q(0, 0), 0.9 * std::cos(r), 1e-12);
  EXPECT_NEAR(a.Q(1, 0), 0.9 * std::sin(r), 1e-12);
  EXPECT_NEAR(a.Q(2, 2), 0.9, 1e-12);
  EXPECT_EQ(c.leader_ids().size(), 4u);
  const continuum::Formation f(c);
  double sum = 0;
  for (const auto& [j, w] : f.weights().at(5)) sum += w;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_NEAR(f.weights().at(5).at(1), 0.25, 1e-12);
}

TEST(TeamConfig, OverrideOfDeltaChangesLambdaMinAsTheFormulaSays) {
  const TeamConfig a = load_team_config(kFiveAgent);
  const TeamConfig b = load_team_config(kFiveAgent, {"team.delta=0.3"});
  EXPECT_DOUBLE_EQ(b.team.delta_m, 0.3);
  const auto ta = continuum::theorem1(continuum::Formation(a), a.team.epsilon_m, a.team.delta_m);
  const auto tb = continuum::theorem1(continuum::Formation(b), b.team.epsilon_m, b.team.delta_m);
  // delta_max depends on geometry and epsilon only; lambda_min = (delta + eps) / (delta_max + eps).
  EXPECT_DOUBLE_EQ(tb.delta_max, ta.delta_max);
  EXPECT_NEAR(tb.lambda_min, (0.3 + 0.28) / (ta.delta_max + 0.28), 1e-12);
  EXPECT_NEAR(tb.lambda_min / ta.lambda_min, 0.58 / 0.68, 1e-12);
}

TEST(TeamConfig, OverrideThatBreaksARuleNamesTheOverride) {
  try {
    load_team_config(kFiveAgent, {"team.epsilon=-1"});
    FAIL() << "accepted a negative epsilon";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("(set by --set team.epsilon)"), std::string::npos)
        << e.what();
  }
  EXPECT_THROW(load_team_config(kFiveAgent, {"team.colour=red"}), ConfigError);
  EXPECT_THROW(load_team_config(kFiveAgent, {"agents.9.id=3"}), ConfigError);
  EXPECT_THROW(load_team_config(kFiveAgent, {"noequals"}), ConfigError);
}

// Each override alone is refused, and the error names its key.
void expect_each_rejected_naming_its_key(std::initializer_list<const char*> overrides) {
  for (const char* bad : overrides) {
    try {
      load_team_config(kFiveAgent, {bad});
      ADD_FAILURE() << "accepted " << bad;
    } catch (const ConfigError& e) {
      const std::string key = std::string(bad).substr(0, std::string(bad).find('='));
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

TEST(TeamConfig, SecurityRenewalDefaultsAndLimits) {
  const TeamConfig d = load_team_config(kFiveAgent);
  EXPECT_DOUBLE_EQ(d.security.renew_after_s, 5.0);
  EXPECT_EQ(d.security.max_renewals, 3);
  const TeamConfig off =
      load_team_config(kFiveAgent, {"security.renew_after=0", "security.max_renewals=1"});
  EXPECT_DOUBLE_EQ(off.security.renew_after_s, 0.0);
  EXPECT_EQ(off.security.max_renewals, 1);
  expect_each_rejected_naming_its_key({"security.renew_after=-1", "security.renew_after=4000",
                                       "security.max_renewals=-1", "security.max_renewals=1.5"});
}

TEST(TeamConfig, VehicleTimeoutsDefaultsAndLimits) {
  const TeamConfig d = load_team_config(kFiveAgent);
  EXPECT_DOUBLE_EQ(d.vehicle.setpoint_timeout_s, 0.5);
  EXPECT_DOUBLE_EQ(d.vehicle.setpoint_loss_hold_s, 1.0);
  EXPECT_DOUBLE_EQ(d.vehicle.command_timeout_s, 0.5);
  EXPECT_DOUBLE_EQ(
      load_team_config(kFiveAgent, {"vehicle.command_timeout=1.25"}).vehicle.command_timeout_s,
      1.25);
  expect_each_rejected_naming_its_key({"vehicle.command_timeout=0", "vehicle.command_timeout=-0.5",
                                       "vehicle.command_timeout=61", "vehicle.command_timeout=.nan",
                                       "vehicle.setpoint_timeout=0"});
}

TEST(TeamConfig, Px4InterfaceKeysDefaultsAndLimits) {
  const TeamConfig d = load_team_config(kFiveAgent, {"vehicle.interface=px4"});
  EXPECT_EQ(d.vehicle.interface, continuum::VehicleInterface::kPx4);
  EXPECT_TRUE(flies_setpoints(d.vehicle.interface));
  EXPECT_STREQ(to_string(d.vehicle.interface), "px4");
  EXPECT_EQ(d.vehicle.px4.messages, continuum::Px4Messages::kV1_15);
  EXPECT_DOUBLE_EQ(d.vehicle.px4.stream_before_offboard_s, 1.0);
  EXPECT_EQ(d.vehicle.px4.command_attempts, 3);
  // Instances by the agents' order, PX4 SITL's namespaces, MAV_SYS_ID = N + 1.
  EXPECT_EQ(d.px4_vehicle(1).instance, 0);
  EXPECT_EQ(d.px4_vehicle(1).ns, "");
  EXPECT_EQ(d.px4_vehicle(1).system_id(), 1);
  EXPECT_EQ(d.px4_vehicle(5).instance, 4);
  EXPECT_EQ(d.px4_vehicle(5).ns, "px4_4");
  const TeamConfig c = load_team_config(
      kFiveAgent, {"vehicle.interface=px4", "vehicle.px4.messages=v1.14",
                   "vehicle.px4.agents={1: {instance: 7}, 2: {instance: 8, namespace: drone_b}}",
                   "vehicle.px4.deny_arming=[3]", "vehicle.px4.leave_offboard={agent: 5, at: 12}"});
  EXPECT_EQ(c.vehicle.px4.messages, continuum::Px4Messages::kV1_14);
  EXPECT_EQ(c.px4_vehicle(1).ns, "px4_7");
  EXPECT_EQ(c.px4_vehicle(1).system_id(), 8);
  EXPECT_EQ(c.px4_vehicle(2).ns, "drone_b");
  EXPECT_EQ(c.vehicle.px4.deny_arming, std::vector<int>{3});
  EXPECT_EQ(c.vehicle.px4.leave_offboard_agent, 5);
  EXPECT_DOUBLE_EQ(c.vehicle.px4.leave_offboard_at_s, 12.0);
  expect_each_rejected_naming_its_key(
      {"vehicle.interface=mavlink", "vehicle.px4.messages=v1.13", "vehicle.px4.ack_timeout=0",
       "vehicle.px4.command_attempts=0", "vehicle.px4.deny_arming=[9]",
       "vehicle.px4.leave_offboard={agent: 9, at: 1}", "vehicle.px4.agents={9: {instance: 1}}",
       "vehicle.px4.agents={1: {instance: 300}}",
       "vehicle.px4.agents={1: {instance: 1, namespace: a/b}}"});
  // Two vehicles on one namespace or instance would read each other's commands.
  for (const char* clash : {"vehicle.px4.agents={1: {instance: 1}}",
                            "vehicle.px4.agents={1: {instance: 9, namespace: px4_1}}"}) {
    try {
      load_team_config(kFiveAgent, {"vehicle.interface=px4", clash});
      ADD_FAILURE() << "accepted " << clash;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("vehicle.px4: agents 1 and 2 share"), std::string::npos)
          << e.what();
    }
  }
}

TEST(TeamConfig, OverrideReachesListElements) {
  const TeamConfig c = load_team_config(kFiveAgent, {"plan.waypoints.1.scale=0.9"});
  EXPECT_NEAR((c.plan.waypoints[1].leaders.at(1) - c.plan.waypoints[1].leaders.at(2)).norm(),
              0.9 * 4.72, 1e-3);
}

TEST(Fingerprint, Fnv1aMatchesPublishedVectors) {
  EXPECT_EQ(continuum::fnv1a64(""), 0xcbf29ce484222325ull);
  EXPECT_EQ(continuum::fnv1a64("a"), 0xaf63dc4c8601ec8cull);
  EXPECT_EQ(continuum::fnv1a64("foobar"), 0x85944171f73967e8ull);
}

TEST(Fingerprint, StableAcrossLoadsAndPresentation) {
  const TeamConfig a = load_team_config(kFiveAgent);
  const TeamConfig b = load_team_config(kFiveAgent);
  EXPECT_EQ(a.fingerprint, b.fingerprint);
  EXPECT_NE(a.fingerprint, 0u);
  // Comments, key order, flow vs block style and quoting do not matter.
  const std::string block = R"(# a comment
plan:
  waypoints:
    - scale: 1.0
agents:
  - role: leader
    id: 1
    position: [0.0, 0.0]
  - {id: 2, role: leader, position: [3.0, 0.0]}
  - {id: 3, role: "leader", position: [0.0, 3.0]}
  - id: 4
    role: follower
    position:
      - 1.0
      - 1.0
    neighbors: [1, 2, 3]
team:
  altitude: 1.0
  delta: 0.1
  epsilon: 0.1
  dimension: 2
)";
  EXPECT_EQ(parse(block).fingerprint, parse(kSmall).fingerprint);
  // The canonical text itself is a valid config with the same fingerprint.
  const std::string five = read(kFiveAgent);
  const std::string canon5 = continuum::canonical_yaml(load_string(five, "five"));
  EXPECT_EQ(parse(canon5).fingerprint, a.fingerprint);
}

TEST(Fingerprint, SensitiveToEveryValueAndToOverrides) {
  const auto base = parse(kSmall).fingerprint;
  EXPECT_NE(parse(kSmall, {"team.delta=0.11"}).fingerprint, base);
  EXPECT_NE(parse(kSmall, {"agents.3.position=[1.0, 1.1]"}).fingerprint, base);
  EXPECT_NE(parse(kSmall, {"plan.segment_duration=3.75"}).fingerprint, base);
  EXPECT_NE(parse(small_with("{scale: 0.9}")).fingerprint, base);
  // An override that restates the file's value changes nothing.
  EXPECT_EQ(parse(kSmall, {"team.delta=0.1"}).fingerprint, base);
}

// Whatever the bytes, the loader either accepts them or says why: it never
// crashes or lets another exception escape. When it accepts, core's
// constructors accept the result too (validation covers their preconditions).
void expect_config_error_or_valid(const std::string& text, int& rejected) {
  try {
    const TeamConfig c = parse(text);
    if (!c.single_vehicle()) {
      const continuum::Formation f(c);
      (void)continuum::theorem1(f, c.team.epsilon_m, c.team.delta_m);
      (void)continuum::PlanTrajectory(c.plan, f).min_singular_value();
    }
  } catch (const ConfigError&) {
    ++rejected;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "escaped: " << e.what() << "\n--- input ---\n" << text;
  }
}

TEST(Robustness, TruncatedFilesGiveConfigError) {
  const std::string five = read(kFiveAgent);
  ASSERT_GT(five.size(), 500u);
  int rejected = 0, tried = 0;
  for (std::size_t n = 0; n < five.size(); n += 7, ++tried)
    expect_config_error_or_valid(five.substr(0, n), rejected);
  // Only cuts after a complete waypoint line leave a valid (shorter) plan.
  EXPECT_GT(rejected, tried * 3 / 4);
}

TEST(Robustness, RandomGarbageGivesConfigError) {
  std::mt19937_64 rng(20240611);
  const std::vector<std::string> tokens = {
      "team",     "agents",    "plan",     "waypoints", "leaders", "scale", "id", "role",  "leader",
      "follower", "neighbors", "position", ":",         " ",       "\n",    "  ", "- ",    "{",
      "}",        "[",         "]",        ",",         "1",       "-2.5",  "0",  "1e308", "nan",
      "~",        "\"",        "'",        "&a",        "*a",      "!!map", "#",  "\t",    "?"};
  std::uniform_int_distribution<std::size_t> pick(0, tokens.size() - 1);
  std::uniform_int_distribution<int> len(0, 60);
  int rejected = 0;
  for (int i = 0; i < 300; ++i) {
    std::string text;
    for (int k = len(rng); k > 0; --k) text += tokens[pick(rng)];
    expect_config_error_or_valid(text, rejected);
  }
  EXPECT_EQ(rejected, 300);
  // Raw bytes, including NUL and invalid UTF-8.
  std::uniform_int_distribution<int> byte(0, 255);
  for (int i = 0; i < 200; ++i) {
    std::string text;
    for (int k = len(rng) * 4; k > 0; --k) text += static_cast<char>(byte(rng));
    expect_config_error_or_valid(text, rejected);
  }
  EXPECT_EQ(rejected, 500);
}

TEST(Robustness, MutatedPaperConfigIsAcceptedOrRejectedCleanly) {
  std::mt19937_64 rng(7);
  const std::string five = read(kFiveAgent);
  const std::string alphabet = "0123456789.-+e:[]{},# \nabc";
  std::uniform_int_distribution<std::size_t> where(0, five.size() - 1);
  std::uniform_int_distribution<std::size_t> what(0, alphabet.size() - 1);
  int rejected = 0;
  for (int i = 0; i < 400; ++i) {
    std::string text = five;
    for (int k = 0; k < 3; ++k) text[where(rng)] = alphabet[what(rng)];
    expect_config_error_or_valid(text, rejected);
  }
  // Many mutations land in comments and change nothing; many do not.
  EXPECT_GT(rejected, 0);
}

}  // namespace
