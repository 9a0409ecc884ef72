// Faults injected in simulated time (continuum-launch --fault, docs/
// reliability.md), end to end in lockstep: each lands at the tick its time
// names, the launcher acts on it before the simulator goes on, the dead
// agent is lost at that very tick on the launcher's evidence, and the same
// fault twice gives the same figures.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "../e2e/run.hpp"

using continuum::test::bin;
using continuum::test::run;
using continuum::test::source;
using nlohmann::json;

namespace {

json parse(const continuum::test::RunResult& r) {
  try {
    return json::parse(r.out);
  } catch (const json::exception& e) {
    ADD_FAILURE() << "stdout is not JSON: " << e.what() << "\n" << r.out << "\n" << r.err;
    return json::object();
  }
}

continuum::test::RunResult launch(const std::vector<std::string>& extra,
                                  const std::string& config = "config/five_agent.yaml") {
  std::vector<std::string> argv{bin("continuum-launch"), source(config), "--json"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return run(argv, 300.0);
}

// The figures of a lockstep flight that do not depend on the wall clock:
// the verdict, every constraint's margin, every agent's deviations, what the
// simulator saw (contacts, crashes, losses, faults).
json figures(const json& j) {
  json f;
  const json& m = j["monitor"];
  f["held"] = m["held"];
  f["sim_time_s"] = j["sim_time_s"];
  f["constraints"] = m["constraints"];
  f["lost"] = m["lost_agents"];
  for (const auto& [id, a] : j["agents"].items())
    for (const char* k : {"local_deviation", "global_deviation"}) f["agents"][id][k] = a[k];
  for (const char* k : {"contacts", "crashes", "lost_agents", "faults", "ticks"})
    f["sim"][k] = j["sim"][k];
  return f;
}

void expect_killed_at_its_tick(const continuum::test::RunResult& r, const json& j, int id,
                               double at_s) {
  EXPECT_EQ(r.status, 4) << r.err;
  EXPECT_EQ(j["outcome"], "agent_failed") << r.err;
  const std::string name = "agent " + std::to_string(id);
  EXPECT_EQ(j["processes"][name], "killed by SIGKILL") << r.err;
  EXPECT_NE(r.err.find(name + " killed by SIGKILL during the flight"), std::string::npos) << r.err;
  const json& sim = j["sim"];
  ASSERT_EQ(sim["faults"].size(), 1u) << sim.dump(2);
  // The first tick at or after at_s (400 Hz).
  const double tick_s = sim["faults"][0]["time_s"].get<double>();
  EXPECT_GE(tick_s, at_s - 1e-9);
  EXPECT_LT(tick_s, at_s + 1.0 / 400.0);
  // Lost at the very tick of the kill, on the launcher's word, not a lease later.
  ASSERT_TRUE(sim["lost_agents"].contains(std::to_string(id))) << sim.dump(2);
  EXPECT_DOUBLE_EQ(sim["lost_agents"][std::to_string(id)].get<double>(), tick_s);
  EXPECT_EQ(sim["lost_agents"].size(), 1u) << sim.dump(2);
  EXPECT_NE(
      r.err.find("continuum-sim: agent " + std::to_string(id) + " ended (the launcher saw it)"),
      std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("continuum-sim: agent " + std::to_string(id) + ": liveliness lost"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(sim["flight_done"].get<bool>()) << sim.dump(2);
}

}  // namespace

TEST(InjectedFaults, AKillLandsAtTheSameTickAndGivesTheSameFiguresTwice) {
  const std::vector<std::string> args{"--fault", "kill@10.42:5", "--set",
                                      "team.follower_mode=local"};
  const auto a = launch(args);
  const json ja = parse(a);
  expect_killed_at_its_tick(a, ja, 5, 10.42);
  EXPECT_EQ(ja["sim"]["crashes"], json::array({5})) << ja["sim"].dump(2);  // motors: it falls
  const auto b = launch(args);
  const json jb = parse(b);
  expect_killed_at_its_tick(b, jb, 5, 10.42);
  EXPECT_EQ(figures(ja), figures(jb)) << figures(ja).dump(2) << "\n" << figures(jb).dump(2);
  std::printf("kill@10.42:5 (motors, local): lost at t = %.4f s both times; contacts %d\n",
              ja["sim"]["lost_agents"]["5"].get<double>(), ja["sim"]["contacts"].get<int>());
}

TEST(InjectedFaults, AStoppedAgentIsLostAtItsTickAndTheRunEnds) {
  const auto r = launch({"--fault", "stop@9:3", "--set", "vehicle.interface=setpoint"});
  const json j = parse(r);
  EXPECT_NE(r.err.find("fault stop of agent 3 at t = 9.000 s"), std::string::npos) << r.err;
  const json& sim = j["sim"];
  ASSERT_TRUE(sim["lost_agents"].contains("3")) << sim.dump(2);
  EXPECT_DOUBLE_EQ(sim["lost_agents"]["3"].get<double>(), 9.0);
  EXPECT_TRUE(sim["flight_done"].get<bool>()) << sim.dump(2);
  EXPECT_NE(j["outcome"], "timeout") << r.err;
}

// One vehicle, whose flight is quick: a vehicle landed in failsafe never says
// its flight is done, so the run goes on to the simulator's time limit.
TEST(InjectedFaults, MocapLossLandsTheVehicleInPlace) {
  const auto r = launch({"--fault", "mocap-loss@5:1"}, "config/single_square.yaml");
  const json j = parse(r);
  const json& sim = j["sim"];
  ASSERT_EQ(sim["faults"].size(), 1u) << sim.dump(2);
  EXPECT_EQ(sim["faults"][0]["fault"], "mocap-loss@5:1");
  EXPECT_EQ(sim["faults"][0]["tick"], 2000);  // 5 s at 400 Hz
  EXPECT_GT(sim["mocap_lost"]["1"].get<int>(), 0);
  EXPECT_TRUE(sim["lost_agents"].empty()) << sim.dump(2);
  EXPECT_EQ(sim["crashes"], json::array()) << sim.dump(2);
  EXPECT_EQ(j["monitor"]["agents"]["1"]["last_mode"], "landed") << j["monitor"].dump(2);
  EXPECT_NE(r.err.find("the simulator drops its mocap from now on"), std::string::npos) << r.err;
}

TEST(InjectedFaults, ALinkCutSilencesTheAgentsStatesFromItsTime) {
  const auto r = launch({"--fault", "link-cut@9:5", "--set", "team.follower_mode=local"});
  const json j = parse(r);
  const json& f4 = j["monitor"]["faults"]["agents"]["4"];
  ASSERT_FALSE(f4["first_fallback_s"].is_null()) << j["monitor"]["faults"].dump(2);
  // Follower 4 falls back control.neighbor_timeout after 5's last state.
  EXPECT_GT(f4["first_fallback_s"].get<double>(), 9.0);
  EXPECT_LT(f4["first_fallback_s"].get<double>(), 9.0 + 0.25 + 0.05);
}

TEST(InjectedFaults, ASimKillEndsTheRunAtItsTick) {
  const auto r = launch({"--fault", "sim-kill@9"});
  EXPECT_EQ(r.status, 4) << r.err;
  EXPECT_NE(r.err.find("fault sim-kill at t = 9.000 s"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("sim killed by SIGKILL"), std::string::npos) << r.err;
  const json j = parse(r);
  for (int id = 1; id <= 5; ++id)
    EXPECT_EQ(j["processes"]["agent " + std::to_string(id)], "exited with status 3") << r.err;
}

TEST(InjectedFaults, ABadSpecIsRefusedNamingIt) {
  for (const char* spec : {"explode@3:1", "kill@3", "kill@-1:2", "sim-kill@3:1"}) {
    const auto r =
        run({bin("continuum-launch"), source("config/five_agent.yaml"), "--fault", spec}, 30.0);
    EXPECT_EQ(r.status, 2) << spec << "\n" << r.err;
    EXPECT_NE(r.err.find(std::string("--fault ") + spec), std::string::npos) << r.err;
  }
  const auto r =
      run({bin("continuum-launch"), source("config/five_agent.yaml"), "--fault", "kill@3:9"}, 30.0);
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("the team has no agent 9"), std::string::npos) << r.err;
}
