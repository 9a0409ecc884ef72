// Generated local-mode teams (issue 24) flown over DDS in lockstep with the
// setpoint interface, in calm air and in the paper's wind: continuum-plan
// check calls them safe with every follower's propagated bound A_i delta_l,
// the monitor finds every constraint held, every vehicle keeps the local
// deviation delta_l the bound assumes, and every follower's measured global
// deviation stays within its printed bound.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "run.hpp"

using continuum::test::bin;
using continuum::test::run;
using nlohmann::json;

namespace {

// The paper's outdoor wind (config/five_agent_local_wind.yaml).
const std::vector<std::string> kWind{
    "--set", "simulation.wind.speed_m_s=0.939",
    "--set", "simulation.wind.direction_deg=75",
    "--set", "simulation.turbulence.sigma_m_s=[0.186, 0.186, 0.094]"};

struct Flight {
  json check, flight;
  double worst_ratio = 0.0;  ///< max over followers of measured global / printed bound
};

// plan: a --set value for plan.waypoints (empty: the generated plan).
Flight fly_local(int agents, const std::string& plan, bool wind, bool discovery_server) {
  const auto start = std::chrono::steady_clock::now();
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("continuum-e2e-local-" + std::to_string(::getpid()) + "-" + std::to_string(agents));
  std::filesystem::create_directories(dir);
  const std::string team = (dir / "team.yaml").string();
  Flight out;
  const auto g = run({bin("continuum-team"), "generate", "--agents", std::to_string(agents),
                      "--spacing", "3", "--follower-mode", "local", "-o", team});
  EXPECT_EQ(g.status, 0) << g.err;
  std::vector<std::string> sets;
  if (!plan.empty()) sets = {"--set", "plan.waypoints=" + plan};
  std::vector<std::string> check{bin("continuum-plan"), "check", team, "--json"};
  check.insert(check.end(), sets.begin(), sets.end());
  const auto c = run(check);
  EXPECT_EQ(c.status, 0) << c.out << c.err;
  out.check = json::parse(c.out, nullptr, false);
  EXPECT_EQ(out.check.value("local_verdict", ""), "safe");

  std::vector<std::string> argv{bin("continuum-launch"),
                                team,
                                "--json",
                                "--no-monitor-live",
                                "--timeout",
                                "1500",
                                "--set",
                                "vehicle.interface=setpoint"};
  argv.insert(argv.end(), sets.begin(), sets.end());
  if (wind) argv.insert(argv.end(), kWind.begin(), kWind.end());
  // A large team on a loaded machine: a wall-clock liveliness lease of 0.5 s
  // expires for live teammates; lockstep figures do not depend on it.
  if (discovery_server)
    argv.insert(argv.end(), {"--discovery-server", "--set", "faults.liveliness_lease=5"});
  const auto f = run(argv, 1800);
  std::string tail;
  for (std::size_t p = 0, q; p < f.err.size(); p = q + 1) {
    q = f.err.find('\n', p);
    if (q == std::string::npos) q = f.err.size();
    const std::string line = f.err.substr(p, q - p);
    if (line.find("continuum-launch:") != std::string::npos ||
        line.find("[monitor]") != std::string::npos)
      tail += line + "\n";
  }
  if (tail.size() > 6000) tail = tail.substr(tail.size() - 6000);
  EXPECT_EQ(f.status, 0) << tail;
  out.flight = json::parse(f.out, nullptr, false);
  std::filesystem::remove_all(dir);

  const json& j = out.flight;
  if (!(j.is_object() && j.contains("monitor") && j.contains("agents") && out.check.is_object())) {
    ADD_FAILURE() << "no flight report: " << f.out.substr(0, 2000) << tail;
    return out;
  }
  EXPECT_TRUE(j["monitor"].value("held", false));
  for (const char* k : {"containment", "collision", "local_deviation", "global_deviation"}) {
    EXPECT_TRUE(j["monitor"]["constraints"][k]["held"].get<bool>()) << k;
    EXPECT_GT(j["monitor"]["constraints"][k]["worst_margin_m"].get<double>(), 0.0) << k;
  }
  EXPECT_EQ(j["monitor"]["contacts"], 0);
  const double delta_l = out.check["delta_local"].get<double>();
  const json& bound = out.check["local_deviation_bound_per_agent"];
  for (const auto& [id, a] : j["agents"].items()) {
    EXPECT_TRUE(a.value("mission_complete", false)) << id;
    EXPECT_FALSE(a.value("crashed", true)) << id;
    // The premise of the bound: every vehicle within delta_l of its local setpoint.
    EXPECT_LE(a["local_deviation"]["max"].get<double>(), delta_l) << id;
    const double g_max = a["global_deviation"]["max"].get<double>();
    EXPECT_LE(g_max, bound[id].get<double>()) << "agent " << id;
    if (a.value("role", "") == "follower")
      out.worst_ratio = std::max(out.worst_ratio, g_max / bound[id].get<double>());
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("[ local team ] N %d %s: max measured/bound %.3f, sim %.1f s, wall %.1f s\n", agents,
              wind ? "wind" : "calm", out.worst_ratio, j.value("sim_time_s", 0.0), wall);
  return out;
}

// Contract to the generated plan's lambda_min limit and expand again: the
// tightest pose of the generated flight, without its square.
const std::string kContractExpand12 = "[{scale: 1.0}, {scale: 0.721, hold: 1.0}, {scale: 1.0}]";
const std::string kContract50 = "[{scale: 1.0}, {scale: 0.721, hold: 1.0}]";

}  // namespace

TEST(LocalTeam, TwelveAgentsInWindHoldEveryConstraintWithinTheirBound) {
  const Flight f = fly_local(12, kContractExpand12, true, false);
  EXPECT_GT(f.worst_ratio, 0.0);
}

TEST(LocalTeam, FiftyAgentsInCalmAirHoldEveryConstraintWithinTheirBound) {
  const Flight f = fly_local(50, kContract50, false, true);
  EXPECT_GT(f.worst_ratio, 0.0);
}

TEST(LocalTeam, FiftyAgentsInWindHoldEveryConstraintWithinTheirBound) {
  const Flight f = fly_local(50, kContract50, true, true);
  EXPECT_GT(f.worst_ratio, 0.0);
}
