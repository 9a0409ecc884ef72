// The failsafe table of docs/reliability.md, end to end: the real launcher,
// simulator, five agents and monitor over DDS, with faults injected from
// outside (kill -9) or from the config (lossy links). Each test asserts the
// reaction and prints the figures the document quotes.
#include <gtest/gtest.h>

#include <sys/prctl.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "../e2e/run.hpp"
#include "live_run.hpp"

using continuum::test::bin;
using continuum::test::run;
using continuum::test::source;
using nlohmann::json;
namespace ft = continuum::faults_test;
using namespace std::chrono_literals;

namespace {

json parse(const std::string& out, const std::string& err) {
  try {
    return json::parse(out);
  } catch (const json::exception& e) {
    ADD_FAILURE() << "stdout is not JSON: " << e.what() << "\n" << out << "\n" << err;
    return json::object();
  }
}

double seconds(ft::WallClock::duration d) { return std::chrono::duration<double>(d).count(); }

std::vector<std::string> launch(const std::vector<std::string>& extra) {
  std::vector<std::string> argv{bin("continuum-launch"), source("config/five_agent.yaml"),
                                "--json"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  return argv;
}

// Waits until the team is airborne: the simulator says the plan began (7.125 s
// simulated, long after take-off at 0.5 s), then `settle` of wall time, which
// must stay well inside the 22.5 s plan at the interface's speed: motors fly
// at about 6x real time, so 1 s is about 6 s into the plan; the setpoint
// interface flies at up to 25x and gets 0.2 s.
void wait_airborne(ft::LiveRun& l, std::chrono::milliseconds settle = 1000ms) {
  ASSERT_TRUE(l.wait_line("continuum-sim: mission started at", 120.0)) << l.err();
  std::this_thread::sleep_for(settle);
}

// The setpoint interface's settle time (see wait_airborne).
constexpr std::chrono::milliseconds kSetpointSettle = 200ms;

bool setpoint_interface(const std::vector<std::string>& extra) {
  return std::find(extra.begin(), extra.end(), "vehicle.interface=setpoint") != extra.end();
}

// Local mode, follower 5 killed: it is follower 4's in-neighbour, so one run
// shows two rows of the table: the simulator stops vehicle 5's motors (it
// falls, a crash), and follower 4 falls back to its global desired position.
TEST(TeamFaults, AgentKilledItsVehicleFallsANeighbourFallsBackOthersLand) {
  ft::LiveRun l(launch({"--set", "team.follower_mode=local"}));
  wait_airborne(l);
  const auto pid = l.child({"--id", "5"});
  ASSERT_TRUE(pid) << l.err();
  const auto killed_at = ft::WallClock::now();
  ASSERT_EQ(::kill(*pid, SIGKILL), 0);
  const auto lost = l.wait_line("continuum-sim: agent 5 lost", 10.0);
  ASSERT_TRUE(lost) << l.err();
  const int status = l.finish(300.0);
  const double reaction = seconds(*lost - killed_at);
  std::printf("agent 5 SIGKILL -> simulator stops its motors after %.3f s (wall)\n", reaction);
  // The launcher reaps its child and tells the simulator, which takes the
  // vehicle for lost at once; no lease is waited for in lockstep.
  EXPECT_LT(reaction, 3.0);
  EXPECT_NE(l.err().find("continuum-sim: agent 5 ended (the launcher saw it)"), std::string::npos)
      << l.err();
  EXPECT_EQ(status, 4) << l.err();
  EXPECT_NE(l.err().find("agent 5 killed by SIGKILL during the flight"), std::string::npos)
      << l.err();
  const json j = parse(l.out(), l.err());
  EXPECT_EQ(j["outcome"], "agent_failed");
  EXPECT_EQ(j["processes"]["agent 5"], "killed by SIGKILL");
  for (const char* p : {"agent 1", "agent 2", "agent 3", "agent 4", "sim"})
    EXPECT_EQ(j["processes"][p], "exited with status 0") << p << "\n" << l.err();
  const json& sim = j["sim"];
  ASSERT_TRUE(sim["lost_agents"].contains("5")) << sim.dump(2);
  // Nobody else: the teammates' state writers must not block on the dead
  // agent's readers (DdsWatch.AReaderInAKilledProcessDoesNotBlockAWriter).
  EXPECT_EQ(sim["lost_agents"].size(), 1u) << sim.dump(2);
  EXPECT_EQ(l.err().find(" hung, silent for"), std::string::npos) << l.err();
  EXPECT_EQ(sim["crashes"], json::array({5})) << sim.dump(2);
  EXPECT_TRUE(sim["flight_done"].get<bool>()) << sim.dump(2);  // the other four landed
  const json& mon = j["monitor"];
  EXPECT_TRUE(mon["lost_agents"].contains("5")) << mon.dump(2);
  EXPECT_FALSE(mon["held"].get<bool>());
  EXPECT_TRUE(mon["flight_ended"].get<bool>());
  // Follower 4 flew on its global desired position once 5's state was stale.
  const json& f4 = mon["faults"]["agents"]["4"];
  ASSERT_FALSE(f4["first_fallback_s"].is_null()) << mon["faults"].dump(2);
  const double lost_at = sim["lost_agents"]["5"].get<double>();
  const double fallback = f4["first_fallback_s"].get<double>() - lost_at;
  std::printf(
      "agent 5 lost at t = %.4f s (sim); follower 4 in fallback %.4f s later (sim), for "
      "%llu states; monitor: %s\n",
      lost_at, fallback,
      static_cast<unsigned long long>(f4["fallback_states"].get<std::uint64_t>()),
      mon["reason"].get<std::string>().c_str());
  EXPECT_GE(fallback, 0.0);
  EXPECT_LT(fallback, 0.25 + 0.05);  // control.neighbor_timeout, to a state period
  EXPECT_GE(f4["stale_neighbor_events"].get<int>(), 1);
}

// A leader killed: its vehicle falls; the others notice its states stopped,
// hold the formation where the plan was and land together; the monitor
// reports the lost leader.
namespace {

// Flies the paper's team with `extra`, kills leader 1 once airborne and
// checks what every interface does alike: the launcher exits 4 and each other
// agent says the leader is lost. Fills the launcher's JSON.
void kill_leader_one(const std::vector<std::string>& extra, json* out) {
  ft::LiveRun l(launch(extra));
  wait_airborne(l, setpoint_interface(extra) ? kSetpointSettle : 1000ms);
  const auto pid = l.child({"--id", "1"});
  ASSERT_TRUE(pid) << l.err();
  ASSERT_EQ(::kill(*pid, SIGKILL), 0);
  const int status = l.finish(300.0);
  EXPECT_EQ(status, 4) << l.err();
  for (int id = 2; id <= 5; ++id)
    EXPECT_NE(l.err().find("continuum-agent " + std::to_string(id) + ": leader 1 lost"),
              std::string::npos)
        << id << "\n"
        << l.err();
  const json j = parse(l.out(), l.err());
  *out = j;
}

}  // namespace

TEST(TeamFaults, LeaderKilledTheTeamHoldsItsFormationAndLands) {
  json j;
  kill_leader_one({}, &j);
  const json& sim = j["sim"];
  ASSERT_TRUE(sim["lost_agents"].contains("1")) << sim.dump(2);
  EXPECT_EQ(sim["crashes"], json::array({1})) << sim.dump(2);
  EXPECT_TRUE(sim["flight_done"].get<bool>()) << sim.dump(2);  // the four landed, done
  // The simulator's contact list also holds ground crashes (b = -1): the
  // fallen leader's is the only one, no two vehicles touched.
  EXPECT_EQ(sim["contacts"], 1);
  const json& mon = j["monitor"];
  EXPECT_EQ(mon["lost_leaders"], json::array({1})) << mon.dump(2);
  EXPECT_TRUE(mon["flight_ended"].get<bool>());
  const double lost_at = sim["lost_agents"]["1"].get<double>();
  double first = 1e9, last = 0.0;
  for (int id = 2; id <= 5; ++id) {
    const std::string k = std::to_string(id);
    EXPECT_EQ(mon["agents"][k]["last_mode"], "landed") << k;
    const json& land = mon["faults"]["agents"][k]["land_at_s"];
    ASSERT_FALSE(land.is_null()) << k << "\n" << mon["faults"].dump(2);
    first = std::min(first, land.get<double>());
    last = std::max(last, land.get<double>());
    EXPECT_EQ(j["processes"]["agent " + k], "exited with status 0") << k;
  }
  std::printf(
      "leader 1 lost at t = %.4f s (sim); the others began landing %.4f-%.4f s later "
      "(together within %.4f s)\n",
      lost_at, first - lost_at, last - lost_at, last - first);
  // Its states stop at the kill (before lost_at): neighbour timeout + the hold.
  EXPECT_LT(last - lost_at, 0.25 + 1.0 + 0.1);
  EXPECT_LT(last - first, 0.05);  // together, to a few state periods
}

// The setpoint interface, follower 5 killed (local mode): the simulator stops
// waiting for it, but its vehicle does not fall: its autopilot, without
// setpoints, holds where it is for vehicle.setpoint_loss_hold and lands; the
// flight ends once it has disarmed. Follower 4 falls back as with motors.
// Killed before the plan moves anyone (it starts at 60 s here): a vehicle
// holding mid-contraction may be where the plan takes a teammate, and where
// it is depends on the wall time of the kill.
TEST(TeamFaults, SetpointInterfaceAgentKilledItsAutopilotHoldsAndLands) {
  ft::LiveRun l(launch({"--set", "team.follower_mode=local", "--set", "vehicle.interface=setpoint",
                        "--start-at", "60"}));
  // The MissionCommand goes out at 0 s (sim); 1 s of wall time is 1-35 s
  // simulated at this interface's speed: climbing or hovering, and landed
  // (1 s hold, then the descent) long before the plan begins.
  ASSERT_TRUE(l.wait_line("continuum-launch: domain ", 120.0)) << l.err();
  std::this_thread::sleep_for(1000ms);
  const auto pid = l.child({"--id", "5"});
  ASSERT_TRUE(pid) << l.err();
  ASSERT_EQ(::kill(*pid, SIGKILL), 0);
  ASSERT_TRUE(l.wait_line("continuum-sim: agent 5 lost", 10.0)) << l.err();
  const int status = l.finish(300.0);
  EXPECT_EQ(status, 4) << l.err();
  EXPECT_NE(l.err().find("its autopilot holds after"), std::string::npos) << l.err();
  const json j = parse(l.out(), l.err());
  EXPECT_EQ(j["processes"]["agent 5"], "killed by SIGKILL");
  for (const char* p : {"agent 1", "agent 2", "agent 3", "agent 4", "sim"})
    EXPECT_EQ(j["processes"][p], "exited with status 0") << p << "\n" << l.err();
  const json& sim = j["sim"];
  ASSERT_TRUE(sim["lost_agents"].contains("5")) << sim.dump(2);
  EXPECT_EQ(sim["lost_agents"].size(), 1u) << sim.dump(2);
  EXPECT_EQ(sim["crashes"], json::array()) << sim.dump(2);  // it landed, it did not fall
  EXPECT_EQ(sim["contacts"], 0) << sim.dump(2);
  EXPECT_TRUE(sim["flight_done"].get<bool>()) << sim.dump(2);
  const json& mon = j["monitor"];
  EXPECT_TRUE(mon["lost_agents"].contains("5")) << mon.dump(2);
  EXPECT_FALSE(mon["agents"]["5"]["crashed"].get<bool>()) << mon["agents"].dump(2);
  const json& f4 = mon["faults"]["agents"]["4"];
  ASSERT_FALSE(f4["first_fallback_s"].is_null()) << mon["faults"].dump(2);
  // Follower 4 needs its in-neighbours from the plan's start on: it falls back
  // then, at once, as it does when one is lost mid-plan.
  const double needed_at = std::max(sim["lost_agents"]["5"].get<double>(), 60.0);
  const double fallback = f4["first_fallback_s"].get<double>() - needed_at;
  std::printf(
      "setpoint interface: agent 5 lost at t = %.4f s (sim), its vehicle landed by its "
      "autopilot; follower 4 in fallback %.4f s after the plan needed it\n",
      sim["lost_agents"]["5"].get<double>(), fallback);
  EXPECT_GE(fallback, 0.0);
  EXPECT_LT(fallback, 0.25 + 0.05);
}

// The setpoint interface, a leader killed: the others hold the formation and
// land together, as with motors; the leader's own autopilot lands its vehicle.
TEST(TeamFaults, SetpointInterfaceLeaderKilledTheTeamHoldsAndLands) {
  json j;
  kill_leader_one({"--set", "vehicle.interface=setpoint"}, &j);
  const json& sim = j["sim"];
  ASSERT_TRUE(sim["lost_agents"].contains("1")) << sim.dump(2);
  EXPECT_EQ(sim["crashes"], json::array()) << sim.dump(2);
  EXPECT_EQ(sim["contacts"], 0) << sim.dump(2);
  EXPECT_TRUE(sim["flight_done"].get<bool>()) << sim.dump(2);
  const json& mon = j["monitor"];
  EXPECT_EQ(mon["lost_leaders"], json::array({1})) << mon.dump(2);
  for (int id = 2; id <= 5; ++id)
    EXPECT_EQ(mon["agents"][std::to_string(id)]["last_mode"], "landed") << id;
}

namespace {

void simulator_killed_agents_failsafe_and_exit(const std::vector<std::string>& extra) {
  ft::LiveRun l(launch(extra));
  wait_airborne(l, setpoint_interface(extra) ? kSetpointSettle : 1000ms);
  const auto pid = l.child({"--stats-file"});  // only the sim gets one from the launcher
  ASSERT_TRUE(pid) << l.err();
  const auto killed_at = ft::WallClock::now();
  ASSERT_EQ(::kill(*pid, SIGKILL), 0);
  double slowest = 0.0;
  for (int id = 1; id <= 5; ++id) {
    const std::string who = "continuum-agent " + std::to_string(id) + ": the simulator was lost";
    const auto at = l.wait_line(who, 10.0);
    ASSERT_TRUE(at) << who << "\n" << l.err();
    slowest = std::max(slowest, seconds(*at - killed_at));
  }
  std::printf("simulator SIGKILL -> every agent in failsafe and exiting after %.3f s (wall)\n",
              slowest);
  // Its token's lease and, in lockstep, three more with the token lost, or
  // 4 leases (2 s) without a frame, whichever first, checked every 50 ms.
  EXPECT_LT(slowest, 3.0);
  EXPECT_EQ(l.finish(60.0), 4) << l.err();
  EXPECT_NE(l.err().find("sim killed by SIGKILL"), std::string::npos) << l.err();
  const json j = parse(l.out(), l.err());
  for (int id = 1; id <= 5; ++id)
    EXPECT_EQ(j["processes"]["agent " + std::to_string(id)], "exited with status 3") << l.err();
}

}  // namespace

TEST(TeamFaults, SimulatorKilledAgentsFailsafeAndExitLauncherNonZero) {
  simulator_killed_agents_failsafe_and_exit({});
}

// With the setpoint interface the vehicles die with the simulator; the agents
// notice the odometry stopped the same way and exit 3.
TEST(TeamFaults, SetpointInterfaceSimulatorKilledAgentsExitLauncherNonZero) {
  simulator_killed_agents_failsafe_and_exit({"--set", "vehicle.interface=setpoint"});
}

// After the kills above (shared-memory files of dead processes left behind),
// a run starts and flies cleanly.
TEST(TeamFaults, AfterKillsTheNextRunStartsCleanly) {
  const auto r = run({bin("continuum-launch"), source("config/single_square.yaml"), "--json"}, 300);
  EXPECT_EQ(r.status, 0) << r.err;
  const json j = parse(r.out, r.err);
  EXPECT_EQ(j["outcome"], "flight_ended");
}

// 20 % bursty loss (Gilbert-Elliott: stationary bad share 0.125 / (0.125 + 0.5)
// = 20 %, mean burst 2 samples) on the mocap and on every in-neighbour link:
// the paper's global-mode flight still holds collision avoidance and
// containment, and the run says how many samples were lost.
TEST(TeamFaults, TwentyPercentBurstyLossGlobalFlightHolds) {
  const std::vector<std::string> sets = {
      "simulation.mocap.p_good_to_bad=0.125", "simulation.mocap.p_bad_to_good=0.5",
      "faults.neighbor_link.p_good_to_bad=0.125", "faults.neighbor_link.p_bad_to_good=0.5"};
  std::vector<std::string> extra;
  for (const auto& s : sets) extra.insert(extra.end(), {"--set", s});
  const auto r = run(launch(extra), 300);
  const json j = parse(r.out, r.err);
  ASSERT_TRUE(j.contains("monitor")) << r.err;
  for (const char* c : {"collision", "containment"})
    EXPECT_TRUE(j["monitor"]["constraints"][c]["held"].get<bool>()) << c << "\n" << r.err;
  std::uint64_t lost = 0;
  for (const auto& [id, n] : j["sim"]["mocap_lost"].items()) lost += n.get<std::uint64_t>();
  const double sim_time = j["sim_time_s"].get<double>();
  const double offered = 5.0 * 60.0 * sim_time;
  std::printf("mocap: %llu of ~%.0f samples lost (%.1f %%) over %.2f s; monitor %s; exit %d\n",
              static_cast<unsigned long long>(lost), offered, 100.0 * lost / offered, sim_time,
              j["monitor"]["status"].get<std::string>().c_str(), r.status);
  EXPECT_GT(lost, 0.15 * offered);
  EXPECT_LT(lost, 0.25 * offered);
  EXPECT_EQ(r.status, 0) << r.err;  // the deviations held too
}

// The same loss with followers in local mode, where the in-neighbour links
// matter: about 20 % of the followers' in-neighbour states are lost, the
// followers fly on the rest, and the constraints still hold.
TEST(TeamFaults, TwentyPercentBurstyLossLocalFlightHolds) {
  const std::vector<std::string> sets = {
      "team.follower_mode=local", "simulation.mocap.p_good_to_bad=0.125",
      "simulation.mocap.p_bad_to_good=0.5", "faults.neighbor_link.p_good_to_bad=0.125",
      "faults.neighbor_link.p_bad_to_good=0.5"};
  std::vector<std::string> extra;
  for (const auto& s : sets) extra.insert(extra.end(), {"--set", s});
  const auto r = run(launch(extra), 300);
  const json j = parse(r.out, r.err);
  ASSERT_TRUE(j.contains("monitor")) << r.err;
  for (const char* c : {"collision", "containment"})
    EXPECT_TRUE(j["monitor"]["constraints"][c]["held"].get<bool>()) << c << "\n" << r.err;
  const double sim_time = j["sim_time_s"].get<double>();
  // Two followers, three in-neighbours each, 60 states a second.
  const double offered = 2.0 * 3.0 * 60.0 * sim_time;
  const auto lost = j["monitor"]["faults"]["link_lost_total"].get<std::uint64_t>();
  std::printf(
      "in-neighbour links: %llu of ~%.0f states lost (%.1f %%); fallback states %llu / "
      "%llu; monitor %s; exit %d\n",
      static_cast<unsigned long long>(lost), offered, 100.0 * lost / offered,
      static_cast<unsigned long long>(
          j["monitor"]["faults"]["agents"]["4"]["fallback_states"].get<std::uint64_t>()),
      static_cast<unsigned long long>(
          j["monitor"]["faults"]["agents"]["5"]["fallback_states"].get<std::uint64_t>()),
      j["monitor"]["status"].get<std::string>().c_str(), r.status);
  EXPECT_GT(lost, 0.15 * offered);
  EXPECT_LT(lost, 0.25 * offered);
  // Local followers' global deviation compounds past delta even on a clean
  // link with the default (ArduCopter) cascade (docs/theory.md, section 6): the
  // claim here is collision avoidance and containment, so a verdict of 1 is fine.
  EXPECT_TRUE(r.status == 0 || r.status == 1) << r.err;
  EXPECT_TRUE(j["monitor"]["constraints"]["local_deviation"]["held"].get<bool>()) << r.err;
}

// A stall short of the liveliness lease (SIGSTOP, then SIGCONT): nothing may
// call agent 5 dead, but its streams miss their DEADLINEs. The lease is 1.5 s
// here so that the 0.6 s stall cannot reach it.
constexpr auto kStall = 600ms;
const std::vector<std::string> kStallSets = {"--set", "team.follower_mode=local", "--set",
                                             "faults.liveliness_lease=1.5"};

json flight_figures(const json& j) {
  json f = j.at("agents");
  f["constraints"] = j.at("monitor").at("constraints");
  f["sim_time_s"] = j.at("sim_time_s");
  return f;
}

// Real time, local mode: follower 4 reads in-neighbour 5's states with a
// 0.25 s DEADLINE (15 periods at 60 Hz). When 5 stalls, 4 stops using it at
// the missed deadline, flies its global desired position, and goes back to
// local mode when 5 is heard again; the monitor shows the fallback. The
// neighbour timeout (simulated time) is 1 s here: longer than the stall, so
// only the DDS deadline can have made 4 fall back.
TEST(TeamFaults, RealTimeStalledInNeighbourIsDroppedAtItsDeadlineAndTakenBack) {
  std::vector<std::string> extra = kStallSets;
  // vehicle.command_timeout beyond the stall: with the 0.5 s default its
  // ESCs stop its motors for the stall's last 0.1 s, and in one make test
  // vehicle 5 crashed so (docs/reliability.md); this test is about the
  // deadline, so its vehicle flies on its last command throughout.
  for (const char* s : {"--realtime", "--set", "plan.segment_duration=2", "--set",
                        "control.neighbor_timeout=1.0", "--set", "vehicle.command_timeout=1.0"})
    extra.emplace_back(s);
  ft::LiveRun l(launch(extra));
  ASSERT_TRUE(l.wait_line("mission start at", 60.0)) << l.err();
  // Real time from here: the mission starts at 7.125 s (simulated), the plan
  // lasts 12 s; stall 5 a few seconds into it.
  std::this_thread::sleep_for(10s);
  const auto pid = l.child({"--id", "5"});
  ASSERT_TRUE(pid) << l.err();
  const auto stopped = ft::WallClock::now();
  ASSERT_EQ(::kill(*pid, SIGSTOP), 0);
  const auto dropped = l.wait_line("continuum-agent 4: in-neighbour 5 silent", 2.0);
  std::this_thread::sleep_until(stopped + kStall);
  ASSERT_EQ(::kill(*pid, SIGCONT), 0);
  const auto back = l.wait_line("continuum-agent 4: in-neighbour 5 heard again", 5.0);
  const int status = l.finish(120.0);
  ASSERT_TRUE(dropped) << l.err();
  ASSERT_TRUE(back) << l.err();
  const double drop_s = seconds(*dropped - stopped), back_s = seconds(*back - stopped);
  std::printf(
      "agent 5 stalled %.1f s (real time): follower 4 dropped it %.3f s after the stall began "
      "(state DEADLINE 0.25 s), took it back %.3f s after\n",
      std::chrono::duration<double>(kStall).count(), drop_s, back_s);
  // Its last state was up to a state period (1/60 s) before the stall.
  EXPECT_GE(drop_s, 0.25 - 1.0 / 60.0 - 0.01);
  EXPECT_LT(drop_s, 0.5);
  EXPECT_LT(back_s, 1.2);
  EXPECT_TRUE(status == 0 || status == 1) << status << "\n" << l.err();  // a verdict, no fault
  const json j = parse(l.out(), l.err());
  const json& f4 = j["monitor"]["faults"]["agents"]["4"];
  ASSERT_GT(f4["fallback_states"].get<std::uint64_t>(), 0u) << j["monitor"]["faults"].dump(2);
  const double fallback_s =
      f4["last_fallback_s"].get<double>() - f4["first_fallback_s"].get<double>();
  std::printf(
      "monitor: follower 4 in fallback for %llu states over %.3f s (sim); 4 counted %d "
      "missed deadlines, the monitor %d of 5's states, the sim %d of 5's commands\n",
      static_cast<unsigned long long>(f4["fallback_states"].get<std::uint64_t>()), fallback_s,
      f4["deadlines_missed"].get<int>(),
      j["monitor"]["faults"]["agents"]["5"]["state_deadlines_missed"].get<int>(),
      j["sim"]["command_deadlines_missed"].value("5", 0));
  EXPECT_LT(fallback_s, 0.8);  // the stall less the deadline, plus delivery
  EXPECT_GE(f4["deadlines_missed"].get<int>(), 1);
  EXPECT_GE(j["monitor"]["faults"]["agents"]["5"]["state_deadlines_missed"].get<int>(), 1);
  EXPECT_GE(j["sim"]["command_deadlines_missed"].value("5", 0), 1) << j["sim"].dump(2);
  EXPECT_NE(l.err().find("continuum-sim: agent 5: no motor command within its"), std::string::npos);
  EXPECT_TRUE(j["sim"]["command_timeouts"].empty()) << j["sim"].dump(2);
  EXPECT_TRUE(j["sim"]["lost_agents"].empty()) << j["sim"].dump(2);
  for (int id = 1; id <= 5; ++id)
    EXPECT_EQ(j["processes"]["agent " + std::to_string(id)], "exited with status 0") << id;
}

// Lockstep, the simulator itself stalls for 0.8 s: longer than the 0.5 s
// lease, so every agent's view of its token lapses, and every vehicle looks
// silent to it at once. Nothing may be cut and nobody may exit: the flight is
// the undisturbed one (seen once in CI before the simulator wanted a witness
// and a lasting loss: all five vehicles cut together).
TEST(TeamFaults, LockstepSimulatorStallChangesNothing) {
  const auto r = run(launch({}), 300);
  const json a = parse(r.out, r.err);
  ft::LiveRun l(launch({}));
  wait_airborne(l);
  const auto pid = l.child({"--stats-file"});  // only the sim gets one from the launcher
  ASSERT_TRUE(pid) << l.err();
  ASSERT_EQ(::kill(*pid, SIGSTOP), 0);
  std::this_thread::sleep_for(800ms);
  ASSERT_EQ(::kill(*pid, SIGCONT), 0);
  const int status = l.finish(300.0);
  EXPECT_EQ(status, 0) << l.err();
  const json b = parse(l.out(), l.err());
  ASSERT_TRUE(a.contains("agents") && b.contains("agents")) << r.err << "\n" << l.err();
  EXPECT_EQ(flight_figures(a).dump(), flight_figures(b).dump());
  EXPECT_TRUE(b["sim"]["lost_agents"].empty()) << b["sim"].dump(2);
  for (int id = 1; id <= 5; ++id)
    EXPECT_EQ(b["processes"]["agent " + std::to_string(id)], "exited with status 0") << id;
  std::printf(
      "simulator stalled 0.8 s in lockstep: nobody cut, the flight is the undisturbed one%s\n",
      l.err().find("liveliness lost") != std::string::npos ? " (tokens lapsed meanwhile)" : "");
}

// Real time: a killed leader's states stop; every other agent's reader of
// them misses its 0.25 s DEADLINE and declares the leader lost (the team
// holds its formation and lands). The neighbour timeout (simulated time) is
// 1 s here, so the deadline must have done it.
TEST(TeamFaults, RealTimeKilledLeaderIsLostAtItsStateDeadline) {
  ft::LiveRun l(launch(
      {"--realtime", "--set", "plan.segment_duration=2", "--set", "control.neighbor_timeout=1.0"}));
  ASSERT_TRUE(l.wait_line("mission start at", 60.0)) << l.err();
  std::this_thread::sleep_for(10s);
  const auto pid = l.child({"--id", "1"});
  ASSERT_TRUE(pid) << l.err();
  const auto killed_at = ft::WallClock::now();
  ASSERT_EQ(::kill(*pid, SIGKILL), 0);
  double slowest = 0.0;
  for (int id = 2; id <= 5; ++id) {
    const std::string who =
        "continuum-agent " + std::to_string(id) + ": leader 1 lost (its state DEADLINE was missed";
    const auto at = l.wait_line(who, 3.0);
    ASSERT_TRUE(at) << who << "\n" << l.err();
    slowest = std::max(slowest, seconds(*at - killed_at));
  }
  const int status = l.finish(120.0);
  std::printf(
      "leader 1 SIGKILL (real time) -> the four others declared it lost within %.3f s "
      "(wall), by its state DEADLINE\n",
      slowest);
  EXPECT_LT(slowest, 0.6);  // 0.25 s and a state period, plus delivery
  EXPECT_EQ(status, 4) << l.err();
  const json j = parse(l.out(), l.err());
  EXPECT_EQ(j["processes"]["agent 1"], "killed by SIGKILL");
  EXPECT_EQ(j["monitor"]["lost_leaders"], json::array({1})) << j["monitor"].dump(2);
  for (int id = 2; id <= 5; ++id) {
    const std::string k = std::to_string(id);
    EXPECT_EQ(j["processes"]["agent " + k], "exited with status 0") << k << "\n" << l.err();
    EXPECT_EQ(j["monitor"]["agents"][k]["last_mode"], "landed") << k;
  }
  EXPECT_EQ(j["sim"]["crashes"], json::array({1})) << j["sim"].dump(2);
}

// Lockstep, the same stall: the team waits for agent 5 (wall time is not
// simulated time), the state deadlines missed meanwhile are counted, and the
// flight is identical to an undisturbed one.
TEST(TeamFaults, LockstepStallIsCountedAndChangesNothing) {
  const auto r = run(launch(kStallSets), 300);
  const json a = parse(r.out, r.err);
  ft::LiveRun l(launch(kStallSets));
  wait_airborne(l);
  const auto pid = l.child({"--id", "5"});
  ASSERT_TRUE(pid) << l.err();
  ASSERT_EQ(::kill(*pid, SIGSTOP), 0);
  std::this_thread::sleep_for(kStall);
  ASSERT_EQ(::kill(*pid, SIGCONT), 0);
  const int status = l.finish(300.0);
  EXPECT_EQ(status, r.status) << l.err();
  const json b = parse(l.out(), l.err());
  ASSERT_TRUE(a.contains("agents") && b.contains("agents")) << r.err << "\n" << l.err();
  EXPECT_EQ(flight_figures(a).dump(), flight_figures(b).dump());
  const json& fb = b["monitor"]["faults"]["agents"];
  std::printf(
      "lockstep stall %.1f s: agent 4 counted %d missed state deadlines (5's and the "
      "leaders': the whole team paused), the monitor %d of 5's states; the flight is the "
      "undisturbed one\n",
      std::chrono::duration<double>(kStall).count(), fb["4"]["deadlines_missed"].get<int>(),
      fb["5"]["state_deadlines_missed"].get<int>());
  // No DEADLINE on the 400 Hz streams in lockstep (docs/topics.md).
  EXPECT_TRUE(b["sim"]["command_deadlines_missed"].empty()) << b["sim"].dump(2);
  EXPECT_GE(fb["4"]["deadlines_missed"].get<int>(), 1);
  EXPECT_GE(fb["5"]["state_deadlines_missed"].get<int>(), 1);
  EXPECT_EQ(fb["4"]["fallback_states"], a["monitor"]["faults"]["agents"]["4"]["fallback_states"]);
  EXPECT_TRUE(b["sim"]["lost_agents"].empty()) << b["sim"].dump(2);
}

}  // namespace

namespace {

// Ctrl-C in real time lands the team first: every vehicle reports landed,
// nothing crashed, the launcher exits 130 and no process is left.
TEST(TeamFaults, CtrlCInRealTimeLandsTheTeamThenStops) {
  ASSERT_EQ(::prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  ft::LiveRun l(
      {bin("continuum-launch"), source("config/single_square.yaml"), "--json", "--realtime"});
  ASSERT_TRUE(l.wait_line("mission start at", 60.0)) << l.err();
  std::this_thread::sleep_for(4s);  // real time: climbing or holding at ~1.5 m
  const auto sent = ft::WallClock::now();
  ASSERT_EQ(::kill(l.pid(), SIGINT), 0);
  const auto down = l.wait_line("the team is down; stopping", 30.0);
  EXPECT_EQ(l.finish(60.0), 130) << l.err();
  ASSERT_TRUE(down) << l.err();
  std::printf("Ctrl-C (real time) -> team landed and reported down after %.3f s (wall)\n",
              seconds(*down - sent));
  const json j = parse(l.out(), l.err());
  EXPECT_EQ(j["outcome"], "interrupted");
  EXPECT_EQ(j["monitor"]["agents"]["1"]["last_mode"], "landed") << j["monitor"].dump(2);
  EXPECT_EQ(j["sim"]["crashes"], json::array());
  EXPECT_EQ(j["processes"]["sim"], "exited with status 0");
  EXPECT_EQ(j["processes"]["agent 1"], "exited with status 0");
  // Nothing of the team is left: orphans would have been re-parented to us.
  std::this_thread::sleep_for(500ms);
  int st = 0;
  EXPECT_EQ(::waitpid(-1, &st, WNOHANG), -1);
  EXPECT_EQ(errno, ECHILD);
}

// Ctrl-C in lockstep stops the five-vehicle team at once and cleanly.
TEST(TeamFaults, CtrlCInLockstepStopsCleanly) {
  ft::LiveRun l(launch({}));
  // Mid-plan whatever the speed: the whole lockstep flight can take under 2 s.
  wait_airborne(l, 200ms);
  ASSERT_EQ(::kill(l.pid(), SIGINT), 0);
  EXPECT_EQ(l.finish(60.0), 130) << l.err();
  const json j = parse(l.out(), l.err());
  EXPECT_EQ(j["outcome"], "interrupted");
  for (const char* p : {"sim", "agent 1", "agent 2", "agent 3", "agent 4", "agent 5"})
    EXPECT_EQ(j["processes"][p], "exited with status 0") << p << "\n" << l.err();
  EXPECT_EQ(j["processes"]["monitor"], "exited with status 3");
}

}  // namespace
