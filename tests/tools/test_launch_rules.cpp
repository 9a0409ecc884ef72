// The launcher's rules with fabricated inputs (no processes, no DDS): when the
// MissionCommand is written or the participant renewed (MissionWait), the
// waits of a run (startup_waits), the landing timeout, and the output paths
// checked before anything starts.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "continuum/handshakes.hpp"
#include "launcher.hpp"
#include "mission.hpp"
#include "process.hpp"

namespace cl = continuum::launch;
namespace fs = std::filesystem;
using cl::MissionStep;
using ::testing::HasSubstr;

namespace {

cl::MissionReaders readers(std::size_t matched, std::size_t pending = 0, std::size_t stalled = 0) {
  return {matched, pending, stalled};
}

cl::MissionWaitOptions bounded(double wait_s, int renewals, double stall_s = 5.0) {
  return {wait_s, stall_s, renewals};
}

}  // namespace

TEST(MissionWait, WritesOnceEveryReaderMatchedAndNoHandshakePends) {
  cl::MissionWait w(bounded(10.0, 3), 7);
  EXPECT_EQ(w.decide(0.0, readers(6)), MissionStep::kWait);
  EXPECT_EQ(w.decide(1.0, readers(7, 1)), MissionStep::kWait);  // one still authenticating
  EXPECT_EQ(w.decide(2.0, readers(7)), MissionStep::kWrite);
  EXPECT_EQ(w.renewals(), 0);
}

TEST(MissionWait, UnsecuredWritesAtTheMatchWaitWithoutEveryReader) {
  cl::MissionWait w(bounded(10.0, 0), 7);
  EXPECT_EQ(w.decide(100.0, readers(3)), MissionStep::kWait);
  EXPECT_EQ(w.decide(109.9, readers(3)), MissionStep::kWait);
  EXPECT_EQ(w.decide(110.0, readers(3)), MissionStep::kWrite);
}

TEST(MissionWait, AZeroWaitWritesAtTheFirstLook) {
  cl::MissionWait w(bounded(0.0, 0), 7);
  EXPECT_EQ(w.decide(5.0, readers(0)), MissionStep::kWrite);
}

TEST(MissionWait, SecuredRenewsAtTheMatchWaitAndTheNewParticipantWaitsAfresh) {
  cl::MissionWait w(bounded(10.0, 3), 7);
  w.decide(0.0, readers(6));
  EXPECT_EQ(w.decide(10.0, readers(6)), MissionStep::kRenew);
  EXPECT_EQ(w.reason(), cl::RenewReason::kUnmatched);
  EXPECT_EQ(w.renewals(), 1);
  EXPECT_EQ(w.decide(12.0, readers(0)), MissionStep::kWait);  // its clock starts at 12 s
  EXPECT_EQ(w.decide(21.9, readers(6)), MissionStep::kWait);
  EXPECT_EQ(w.decide(22.0, readers(6)), MissionStep::kRenew);
}

TEST(MissionWait, AStalledHandshakeRenewsBeforeTheWaitEnds) {
  cl::MissionWait w(bounded(10.0, 3, 5.0), 7);
  EXPECT_EQ(w.decide(0.0, readers(6, 1, 0)), MissionStep::kWait);
  EXPECT_EQ(w.decide(5.5, readers(6, 1, 1)), MissionStep::kRenew);
  EXPECT_EQ(w.reason(), cl::RenewReason::kStalled);
}

TEST(MissionWait, AStallIsIgnoredWithoutAStallLimit) {
  cl::MissionWait w(bounded(10.0, 3, 0.0), 7);
  EXPECT_EQ(w.decide(0.0, readers(6, 1, 1)), MissionStep::kWait);
  EXPECT_EQ(w.decide(9.0, readers(6, 1, 1)), MissionStep::kWait);
}

TEST(MissionWait, AfterTheLastRenewalTheNextLimitWritesRegardless) {
  cl::MissionWait w(bounded(1.0, 3), 7);
  double t = 0.0;
  for (int i = 0; i < 3; ++i) {
    w.decide(t, readers(6));
    t += 1.0;
    ASSERT_EQ(w.decide(t, readers(6)), MissionStep::kRenew) << i;
  }
  EXPECT_EQ(w.renewals(), 3);
  w.decide(t, readers(6));
  EXPECT_EQ(w.decide(t + 0.5, readers(6, 0, 0)), MissionStep::kWait);
  EXPECT_EQ(w.decide(t + 0.6, readers(6, 1, 1)), MissionStep::kWrite);  // stalled, none left
}

TEST(MissionWait, UnboundedWaitsForEveryReaderHoweverLong) {
  cl::MissionWait w({std::nullopt, 5.0, 0}, 7);
  EXPECT_EQ(w.decide(0.0, readers(6)), MissionStep::kWait);
  EXPECT_EQ(w.decide(1e6, readers(6)), MissionStep::kWait);
  EXPECT_EQ(w.decide(1e6, readers(7)), MissionStep::kWrite);
}

TEST(MissionWait, UnboundedRenewsOnAStallAndOutOfRenewalsWritesOnceAllMatched) {
  cl::MissionWait w({std::nullopt, 5.0, 2}, 7);
  EXPECT_EQ(w.decide(0.0, readers(7, 1, 0)), MissionStep::kWait);
  EXPECT_EQ(w.decide(6.0, readers(7, 1, 1)), MissionStep::kRenew);
  EXPECT_EQ(w.decide(12.0, readers(5, 1, 1)), MissionStep::kRenew);
  EXPECT_EQ(w.renewals(), 2);
  EXPECT_EQ(w.decide(20.0, readers(6, 1, 1)), MissionStep::kWait);   // none left: every reader
  EXPECT_EQ(w.decide(21.0, readers(7, 1, 1)), MissionStep::kWrite);  // despite the handshake
}

TEST(MissionWait, RenewalMessages) {
  const std::vector<continuum::Handshakes::Stalled> stalled = {{"g", "continuum-agent-2", 5.1}};
  cl::MissionWait w(bounded(10.0, 3), 7);
  w.decide(0.0, readers(5));
  w.decide(10.0, readers(5));
  EXPECT_EQ(cl::renewal_message(w, 5, {}),
            "the MissionCommand reached 5 of 7 readers after 10.000 s: a new launcher participant "
            "(Fast DDS 2.9.1 can leave a secured pair unauthenticated for good, docs/security.md)");
  cl::MissionWait s(bounded(10.0, 3), 7);
  s.decide(0.0, readers(5, 1, 1));
  EXPECT_EQ(cl::renewal_message(s, 5, stalled),
            "the DDS Security handshake with continuum-agent-2 (pending 5.1 s) never completed: a "
            "new launcher participant (Fast DDS 2.9.1 can leave a secured pair unauthenticated for "
            "good, docs/security.md)");
  // --mission-only says what every renewing process of the team says.
  cl::MissionWait u({std::nullopt, 5.0, 3}, 7);
  ASSERT_EQ(u.decide(6.0, readers(5, 1, 1)), MissionStep::kRenew);
  continuum::ParticipantRenewal same({5.0, 3});
  ASSERT_TRUE(same.due(false, 1));
  EXPECT_EQ(cl::renewal_message(u, 5, stalled),
            continuum::renewal_line(stalled, "the launcher's", same));
}

TEST(StartupWaits, DefaultsUnsecuredAndSecured) {
  continuum::TeamConfig cfg;
  cfg.agents.resize(5);
  cfg.security.renew_after_s = 4.0;
  cl::Options o;
  auto w = cl::startup_waits(o, cfg);
  EXPECT_DOUBLE_EQ(w.startup_timeout_s, 65.0);
  EXPECT_EQ(w.restarts.max_restarts, 0);
  ASSERT_TRUE(w.mission.match_wait_s);
  EXPECT_DOUBLE_EQ(*w.mission.match_wait_s, 10.0);
  EXPECT_EQ(w.mission.max_renewals, 0);
  o.secure = true;
  o.startup_timeout_s = 7.0;
  o.mission_match_wait_s = 2.5;
  w = cl::startup_waits(o, cfg);
  EXPECT_DOUBLE_EQ(w.startup_timeout_s, 7.0);
  EXPECT_DOUBLE_EQ(w.restarts.after_s, 10.0);
  EXPECT_EQ(w.restarts.max_restarts, 3);
  EXPECT_DOUBLE_EQ(*w.mission.match_wait_s, 2.5);
  EXPECT_DOUBLE_EQ(w.mission.stall_s, 4.0);
  EXPECT_EQ(w.mission.max_renewals, 3);
}

TEST(StartupWaits, MissionOnlyWaitsUnboundedWithTheConfigsRenewals) {
  continuum::TeamConfig cfg;
  cfg.security.max_renewals = 2;
  cl::Options o;
  EXPECT_FALSE(cl::mission_only_wait(o, cfg).match_wait_s);
  EXPECT_EQ(cl::mission_only_wait(o, cfg).max_renewals, 0);  // unsecured: no PKI
  o.pki = "/pki";
  EXPECT_EQ(cl::mission_only_wait(o, cfg).max_renewals, 2);
}

TEST(LandingTimeout, TwiceTheDescentTheSoftStartAndTheLandDetector) {
  cl::TempDir dir("test-launch-rules");
  const std::string path = dir.path() + "/team.yaml";
  std::ofstream(path) << R"(team:
  dimension: 2
  epsilon: 0.28
  delta: 0.4
  altitude: 1.5
agents:
  - {id: 1, role: leader, position: [-2.0, -1.0]}
  - {id: 2, role: leader, position: [2.0, -1.0]}
  - {id: 3, role: leader, position: [0.0, 2.0]}
plan:
  waypoints:
    - {scale: 1.0}
)";
  const auto cfg = continuum::load_team_config(path, {});
  const double expected =
      2.0 * (1.5 / cfg.control.land_speed_m_s + 0.5 + cfg.control.land_detect_s);
  EXPECT_DOUBLE_EQ(cl::landing_timeout_s(cfg), expected);
  auto slower = cfg;
  slower.control.land_speed_m_s /= 2.0;
  EXPECT_DOUBLE_EQ(cl::landing_timeout_s(slower) - cl::landing_timeout_s(cfg),
                   2.0 * 1.5 / cfg.control.land_speed_m_s);
}

TEST(AllDown, LandedOrIdleOrNeverHeardOf) {
  using continuum::FlightMode;
  std::map<int, FlightMode> modes = {{1, FlightMode::kLanded}, {2, FlightMode::kIdle}};
  EXPECT_TRUE(cl::all_down(modes, {1, 2, 3}));
  modes[3] = FlightMode::kLand;
  EXPECT_FALSE(cl::all_down(modes, {1, 2, 3}));
  EXPECT_TRUE(cl::all_down(modes, {1, 2}));
}

class OutputPaths : public ::testing::Test {
 protected:
  cl::TempDir dir{"test-launch-outputs"};
};

TEST_F(OutputPaths, TheMissingDirectoriesOfTheLogAndThePlotAreMade) {
  cl::Options o;
  o.log = dir.path() + "/a/b/flight.csv";
  o.plot_dir = dir.path() + "/figs/run1";
  EXPECT_EQ(cl::prepare_output_paths(o), "");
  EXPECT_TRUE(fs::is_directory(dir.path() + "/a/b"));
  EXPECT_FALSE(fs::exists(o.log));  // the monitor writes it
  EXPECT_TRUE(fs::is_directory(o.plot_dir));
}

TEST_F(OutputPaths, ADirectoryUnderARegularFileIsRefusedNamingTheOption) {
  std::ofstream(dir.path() + "/file") << "x";
  cl::Options o;
  o.log = dir.path() + "/file/x/flight.csv";
  const std::string err = cl::prepare_output_paths(o);
  EXPECT_THAT(
      err, HasSubstr("--log " + o.log + ": cannot create directory " + dir.path() + "/file/x: "));
  cl::Options p;
  p.plot_dir = dir.path() + "/file";
  EXPECT_THAT(cl::prepare_output_paths(p), HasSubstr("--plot " + p.plot_dir + ": "));
  cl::Options c;
  c.emit_compose = dir.path() + "/file/team.yml";
  EXPECT_THAT(cl::prepare_output_paths(c), HasSubstr("--emit-compose " + c.emit_compose + ": "));
}

TEST_F(OutputPaths, WhatEachModeWrites) {
  cl::Options o;
  o.log = "out/flight.csv";
  o.plot_dir = "figs";
  ASSERT_EQ(cl::output_paths(o).size(), 2u);
  EXPECT_EQ(cl::output_paths(o)[0].option, "--log");
  EXPECT_TRUE(cl::output_paths(o)[1].is_dir);
  o.emit_compose = "deploy/team.yml";  // starts nothing: only the compose file
  ASSERT_EQ(cl::output_paths(o).size(), 1u);
  EXPECT_EQ(cl::output_paths(o)[0].path, "deploy/team.yml");
  o.emit_compose.clear();
  o.mission_only = true;
  EXPECT_TRUE(cl::output_paths(o).empty());
  cl::Options here;
  here.log = "flight.csv";  // the working directory
  EXPECT_EQ(cl::prepare_output_paths(here), "");
}

TEST(SummariseEnds, AgentsThatEndedAlikeAreCountedTheOthersNamed) {
  std::vector<std::pair<std::string, std::string>> ends{{"sim", "exited with status 0"}};
  for (int id = 1; id <= 100; ++id)
    ends.emplace_back("agent " + std::to_string(id),
                      id == 14 ? "killed by SIGABRT (core dumped)" : "exited with status 0");
  ends.emplace_back("monitor", "exited with status 1");
  EXPECT_EQ(cl::summarise_ends(ends),
            "sim exited with status 0; 99 agents exited with status 0; agent 14 killed by SIGABRT "
            "(core dumped); monitor exited with status 1");
}

TEST(SummariseEnds, ALoneAgentAndAgentsThatAllEndedDifferentlyAreNamed) {
  EXPECT_EQ(
      cl::summarise_ends({{"sim", "exited with status 0"}, {"agent 1", "exited with status 0"}}),
      "sim exited with status 0; agent 1 exited with status 0");
  EXPECT_EQ(
      cl::summarise_ends({{"agent 1", "exited with status 3"}, {"agent 2", "killed by SIGKILL"}}),
      "agent 1 exited with status 3; agent 2 killed by SIGKILL");
  EXPECT_EQ(cl::summarise_ends({}), "");
}

TEST(UsageJson, PerKindSumsTheContextSwitchesOfEveryProcess) {
  cl::Usage a, b, sim;
  a.user_s = 1.0, a.voluntary_switches = 100, a.involuntary_switches = 7, a.max_rss_kb = 10;
  b.system_s = 2.0, b.voluntary_switches = 50, b.involuntary_switches = 3, b.max_rss_kb = 30;
  sim.voluntary_switches = 9, sim.max_rss_kb = 20;
  const auto j = cl::usage_json({{"agent 1", a}, {"agent 2", b}, {"sim", sim}});
  EXPECT_EQ(j["agent"]["count"], 2);
  EXPECT_EQ(j["agent"]["voluntary_switches"], 150);
  EXPECT_EQ(j["agent"]["involuntary_switches"], 10);
  EXPECT_DOUBLE_EQ(j["agent"]["cpu_s_total"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(j["agent"]["cpu_s_max"].get<double>(), 2.0);
  EXPECT_EQ(j["agent"]["max_rss_kb_max"], 30);
  EXPECT_EQ(j["sim"]["voluntary_switches"], 9);
  EXPECT_EQ(j["sim"]["involuntary_switches"], 0);
}

TEST(LostClearanceJson, JudgesTheSimulatorsLossesInTheOrderTheyFell) {
  const auto cfg =
      continuum::load_team_config(std::string(CONTINUUM_SOURCE_DIR) + "/config/five_agent.yaml");
  EXPECT_TRUE(cl::lost_clearance_json(cfg, nlohmann::json(), 7.125).empty());
  EXPECT_TRUE(
      cl::lost_clearance_json(cfg, {{"lost_agents", nlohmann::json::object()}}, 7.125).empty());
  const nlohmann::json sim = {{"lost_agents", {{"5", 10.42}, {"1", 20.0}}}};
  const nlohmann::json j = cl::lost_clearance_json(cfg, sim, 7.0);
  ASSERT_EQ(j.size(), 2u);
  EXPECT_EQ(j[0]["agent"], 5);  // first lost first
  EXPECT_FALSE(j[0]["clear"].get<bool>());
  EXPECT_EQ(j[0]["closest_agent"], 4);
  EXPECT_NEAR(j[0]["required_m"].get<double>(), 1.36, 1e-12);
  EXPECT_EQ(j[1]["agent"], 1);
  EXPECT_TRUE(j[1].contains("clear"));
  const nlohmann::json bad = cl::lost_clearance_json(cfg, {{"lost_agents", {{"9", 8.0}}}}, 7.0);
  ASSERT_EQ(bad.size(), 1u);
  EXPECT_TRUE(bad[0].contains("error"));
}
