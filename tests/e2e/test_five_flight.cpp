// The paper's two five-quadrotor experiments over DDS: seven processes
// (simulator, five agents, monitor) in lockstep.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "recorded.hpp"
#include "run.hpp"

using continuum::test::bin;
using continuum::test::run;
using continuum::test::source;
using nlohmann::json;

namespace {

/// expect -1: a verdict either way (0 held or 1 violated) is fine.
json launch(const std::string& config, const std::vector<std::string>& extra, int expect = 0) {
  std::vector<std::string> argv{bin("continuum-launch"), source(config), "--json"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const auto r = run(argv, 600);
  const std::string tail = r.err.substr(r.err.size() > 6000 ? r.err.size() - 6000 : 0);
  if (expect < 0)
    EXPECT_TRUE(r.status == 0 || r.status == 1) << r.status << "\n" << tail;
  else
    EXPECT_EQ(r.status, expect) << tail;
  try {
    return json::parse(r.out);
  } catch (const json::exception& e) {
    ADD_FAILURE() << "stdout is not JSON: " << e.what();
    return json::object();
  }
}

json flight_figures(const json& j) {
  json f = j.at("agents");
  f["constraints"] = j.at("monitor").at("constraints");
  f["sim_time_s"] = j.at("sim_time_s");
  return f;
}

}  // namespace

TEST(FiveAgentFlight, GlobalModeHoldsEveryConstraintTwiceIdentically) {
  const auto dir = std::filesystem::temp_directory_path() / "continuum-e2e-five";
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  const std::string log = (dir / "flight.csv").string();
  const json a =
      launch("config/five_agent.yaml", {"--log", log, "--plot", (dir / "plots").string()});
  ASSERT_TRUE(a.contains("monitor")) << a.dump(2);
  EXPECT_TRUE(a["monitor"]["held"].get<bool>());
  for (const char* c : {"containment", "collision", "local_deviation", "global_deviation"}) {
    EXPECT_TRUE(a["monitor"]["constraints"][c]["held"].get<bool>()) << c;
    EXPECT_GT(a["monitor"]["constraints"][c]["worst_margin_m"].get<double>(), 0.0) << c;
  }
  for (int id = 1; id <= 5; ++id)
    EXPECT_TRUE(a["agents"].contains(std::to_string(id))) << a["agents"].dump();

  // The CSV opens as a table with the documented columns, one row per agent and sample.
  std::ifstream in(log);
  std::string header;
  ASSERT_TRUE(std::getline(in, header));
  for (const char* col : {"time_s", "agent", "true_x_m", "local_desired_x_m", "global_desired_x_m"})
    EXPECT_NE(header.find(col), std::string::npos) << header;
  std::size_t rows = 0;
  for (std::string line; std::getline(in, line);) ++rows;
  EXPECT_GT(rows, 5u * 1000u);
  for (const char* png : {"constraints.png", "paths.png"})
    EXPECT_GT(std::filesystem::file_size(dir / "plots" / png), 10'000u) << png;

  const json b = launch("config/five_agent.yaml", {});
  EXPECT_EQ(flight_figures(a).dump(), flight_figures(b).dump());
  continuum::test::expect_as_recorded(a, "five_agent");
  std::filesystem::remove_all(dir);
}

// The setpoint interface: the agents send trajectory setpoints at 60 Hz and
// the simulator's autopilots fly them. The same team holds every constraint,
// repeatably, with deviations near the motors interface's (the setpoint is
// held for a state period, as PX4 holds one).
TEST(FiveAgentFlight, SetpointInterfaceHoldsEveryConstraintTwiceIdentically) {
  const std::vector<std::string> setpoint{"--set", "vehicle.interface=setpoint"};
  const json a = launch("config/five_agent.yaml", setpoint);
  ASSERT_TRUE(a.contains("monitor")) << a.dump(2);
  EXPECT_TRUE(a["monitor"]["held"].get<bool>());
  for (const char* c : {"containment", "collision", "local_deviation", "global_deviation"})
    EXPECT_GT(a["monitor"]["constraints"][c]["worst_margin_m"].get<double>(), 0.0) << c;
  const json b = launch("config/five_agent.yaml", setpoint);
  EXPECT_EQ(flight_figures(a).dump(), flight_figures(b).dump());
  // One exchange per state period, not per control tick.
  ASSERT_TRUE(a.contains("sim")) << a.dump(2);
  const double ticks = a["sim"]["ticks"].get<double>();
  const double exchanges = a["sim"]["exchanges"].get<double>();
  EXPECT_NEAR(ticks / exchanges, 400.0 / 60.0, 0.1);
  // Near the paper's figures of the motors interface (tests/e2e/recorded).
  std::ifstream in(source("tests/e2e/recorded/five_agent.json"));
  const json motors = json::parse(in);
  for (int id = 1; id <= 5; ++id) {
    const std::string key = "agent." + std::to_string(id) + ".global_deviation";
    const double m = motors[key][0].get<double>();
    const double s = a["agents"][std::to_string(id)]["global_deviation"]["mean"].get<double>();
    std::printf("agent %d global deviation mean: setpoint %.4f m, motors %.4f m\n", id, s, m);
    EXPECT_LT(s, m + 0.02) << "agent " << id;
  }
}

TEST(FiveAgentFlight, LocalModeInWindCompoundsFollowersGlobalDeviation) {
  const json j = launch("config/five_agent_local_wind.yaml", {}, -1);
  ASSERT_TRUE(j.contains("agents")) << j.dump(2);
  EXPECT_TRUE(j["monitor"]["constraints"]["collision"]["held"].get<bool>());
  // The paper's plan breaks global deviation here; config/missions/paper_local_wind.yaml
  // is the designed plan for the same poses that holds it (test_e2e_designed).
  EXPECT_FALSE(j["monitor"]["constraints"]["global_deviation"]["held"].get<bool>());
  continuum::test::expect_as_recorded(j, "five_agent_local_wind");
  double leaders_max = 0;
  for (const char* l : {"1", "2", "3"})
    leaders_max = std::max(leaders_max, j["agents"][l]["global_deviation"]["max"].get<double>());
  for (const char* f : {"4", "5"}) {
    const double g = j["agents"][f]["global_deviation"]["max"].get<double>();
    EXPECT_GT(g, j["agents"][f]["local_deviation"]["max"].get<double>()) << "follower " << f;
    EXPECT_GT(g, leaders_max) << "follower " << f;
  }
}
