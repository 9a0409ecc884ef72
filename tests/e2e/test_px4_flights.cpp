// vehicle.interface = px4: the agents fly the simulator's PX4 surface over
// PX4's own topics, types and QoS (docs/px4.md), in lockstep.
#include <gtest/gtest.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run.hpp"

using continuum::test::bin;
using continuum::test::run;
using continuum::test::source;
using nlohmann::json;

namespace {

struct Flight {
  int status = -1;
  std::string err;
  json j;
};

Flight launch(const std::string& config, const std::vector<std::string>& extra) {
  std::vector<std::string> argv{bin("continuum-launch"), source(config), "--json", "--set",
                                "vehicle.interface=px4"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const auto r = run(argv, 300);
  Flight f{r.status, r.err, json::object()};
  try {
    f.j = json::parse(r.out);
  } catch (const json::exception& e) {
    ADD_FAILURE() << "stdout is not JSON: " << e.what() << "\n" << r.err;
  }
  return f;
}

std::string tail(const std::string& s) { return s.substr(s.size() > 6000 ? s.size() - 6000 : 0); }

json flight_figures(const json& j) {
  json f = j.at("agents");
  f["constraints"] = j.at("monitor").at("constraints");
  f["sim_time_s"] = j.at("sim_time_s");
  return f;
}

}  // namespace

TEST(Px4Flight, FiveAgentTeamHoldsEveryConstraintTwiceIdenticallyBesideTheSetpointInterface) {
  const Flight a = launch("config/five_agent.yaml", {});
  ASSERT_EQ(a.status, 0) << tail(a.err);
  ASSERT_TRUE(a.j.contains("monitor")) << a.j.dump(2);
  EXPECT_TRUE(a.j["monitor"]["held"].get<bool>());
  for (const char* c : {"containment", "collision", "local_deviation", "global_deviation"})
    EXPECT_GT(a.j["monitor"]["constraints"][c]["worst_margin_m"].get<double>(), 0.0) << c;
  EXPECT_TRUE(a.j["sim"]["flight_done"].get<bool>()) << a.j["sim"].dump(2);
  EXPECT_TRUE(a.j["sim"]["lost_agents"].empty()) << a.j["sim"].dump(2);
  EXPECT_EQ(a.j["sim"]["contacts"], 0);
  const Flight b = launch("config/five_agent.yaml", {});
  ASSERT_EQ(b.status, 0) << tail(b.err);
  EXPECT_EQ(flight_figures(a.j).dump(), flight_figures(b.j).dump());
  // Beside the setpoint interface's figures (the same autopilot) and the
  // motors interface's recorded ones (tests/e2e/recorded).
  std::vector<std::string> argv{bin("continuum-launch"), source("config/five_agent.yaml"), "--json",
                                "--set", "vehicle.interface=setpoint"};
  const auto sr = run(argv, 300);
  ASSERT_EQ(sr.status, 0) << tail(sr.err);
  const json setpoint = json::parse(sr.out);
  std::ifstream in(source("tests/e2e/recorded/five_agent.json"));
  const json motors = json::parse(in);
  for (int id = 1; id <= 5; ++id) {
    const std::string key = "agent." + std::to_string(id) + ".global_deviation";
    const json& g = a.j["agents"][std::to_string(id)]["global_deviation"];
    const json& s = setpoint["agents"][std::to_string(id)]["global_deviation"];
    std::printf(
        "agent %d global deviation mean / max: px4 %.4f / %.4f m, setpoint %.4f / %.4f m, motors "
        "%.4f m\n",
        id, g["mean"].get<double>(), g["max"].get<double>(), s["mean"].get<double>(),
        s["max"].get<double>(), motors[key][0].get<double>());
    // float32 and a later arming are all that differ from the setpoint interface.
    EXPECT_NEAR(g["mean"].get<double>(), s["mean"].get<double>(), 0.005) << "agent " << id;
    EXPECT_LT(g["mean"].get<double>(), motors[key][0].get<double>() + 0.03) << "agent " << id;
  }
}

// A follower: the team flies on without it (a lone vehicle's loss has no
// teammate whose states show it, so the monitor would wait for it).
TEST(Px4Flight, DeniedArmingExitsTheAgentWithAClearMessageAndTheLauncherNamesIt) {
  const Flight f = launch("config/five_agent.yaml", {"--set", "vehicle.px4.deny_arming=[5]"});
  EXPECT_EQ(f.status, 4) << tail(f.err);
  EXPECT_NE(f.err.find("continuum-sim: agent 5: PX4 denied command 400"), std::string::npos)
      << tail(f.err);
  EXPECT_NE(f.err.find("continuum-agent 5: PX4 arming denied at t = "), std::string::npos)
      << tail(f.err);
  EXPECT_NE(f.err.find("continuum-agent 5: its PX4 vehicle is out of offboard control: exiting "
                       "with status 5"),
            std::string::npos)
      << tail(f.err);
  EXPECT_NE(f.err.find("continuum-launch: agent 5 exited with status 5"), std::string::npos)
      << tail(f.err);
  EXPECT_EQ(f.j["outcome"], "agent_failed") << f.j.dump(2);
  EXPECT_EQ(f.j["processes"]["agent 5"], "exited with status 5") << f.j.dump(2);
  const json& sim = f.j["sim"];
  ASSERT_TRUE(sim["lost_agents"].contains("5")) << sim.dump(2);
  EXPECT_LT(sim["lost_agents"]["5"].get<double>(), 7.125) << sim.dump(2);  // before the plan
  // It never flew: nothing crashed, and the others finished.
  EXPECT_EQ(sim["crashes"], json::array()) << sim.dump(2);
  EXPECT_TRUE(sim["flight_done"].get<bool>()) << sim.dump(2);
  EXPECT_TRUE(f.j["monitor"]["lost_agents"].contains("5")) << f.j["monitor"].dump(2);
}

TEST(Px4Flight, LeavingOffboardMidFlightIsALostVehicleForTheTeam) {
  // Follower 5's PX4 switches out of offboard 5 s into the plan (7.125 s).
  const Flight f = launch("config/five_agent.yaml",
                          {"--set", "vehicle.px4.leave_offboard={agent: 5, at: 12.0}"});
  EXPECT_EQ(f.status, 4) << tail(f.err);
  EXPECT_NE(f.err.find("continuum-sim: agent 5: PX4 left offboard at t = 12.0"), std::string::npos)
      << tail(f.err);
  EXPECT_NE(f.err.find("continuum-agent 5: PX4 offboard lost at t = 12.0"), std::string::npos)
      << tail(f.err);
  const json& j = f.j;
  EXPECT_EQ(j["outcome"], "agent_failed") << j.dump(2);
  EXPECT_EQ(j["processes"]["agent 5"], "exited with status 5") << j.dump(2);
  for (const char* p : {"agent 1", "agent 2", "agent 3", "agent 4", "sim"})
    EXPECT_EQ(j["processes"][p], "exited with status 0") << p << "\n" << tail(f.err);
  const json& sim = j["sim"];
  ASSERT_TRUE(sim["lost_agents"].contains("5")) << sim.dump(2);
  EXPECT_EQ(sim["lost_agents"].size(), 1u) << sim.dump(2);
  EXPECT_GE(sim["lost_agents"]["5"].get<double>(), 12.0) << sim.dump(2);
  EXPECT_EQ(sim["crashes"], json::array()) << sim.dump(2);  // PX4's failsafe landed it
  EXPECT_EQ(sim["contacts"], 0) << sim.dump(2);
  EXPECT_TRUE(sim["flight_done"].get<bool>()) << sim.dump(2);
  const json& mon = j["monitor"];
  EXPECT_TRUE(mon["lost_agents"].contains("5")) << mon.dump(2);
  EXPECT_TRUE(mon["constraints"]["collision"]["held"].get<bool>()) << mon.dump(2);
}

// PX4's topics are outside the team's DDS Security permissions: refused
// before anything starts (docs/px4.md).
TEST(Px4Flight, SecureIsRefusedWithAClearMessage) {
  const auto l = run({bin("continuum-launch"), source("config/five_agent.yaml"), "--secure",
                      "--set", "vehicle.interface=px4"},
                     60);
  EXPECT_EQ(l.status, 2) << l.err;
  EXPECT_NE(l.err.find("vehicle.interface px4 is not secured"), std::string::npos) << l.err;
  const auto a = run({bin("continuum-agent"), "--config", source("config/five_agent.yaml"), "--id",
                      "1", "--set", "vehicle.interface=px4", "--security", "/nonexistent"},
                     60);
  EXPECT_EQ(a.status, 2) << a.err;
  EXPECT_NE(a.err.find("vehicle.interface px4 is not secured"), std::string::npos) << a.err;
}
