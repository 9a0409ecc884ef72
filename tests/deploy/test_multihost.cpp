// The paper's five-agent flight with the simulator, each agent, the monitor
// (and the launcher, and the discovery server) each in a network namespace of
// its own, joined by veth pairs to a bridge in yet another namespace: every DDS
// sample crosses a real interface over UDP (config/dds_multihost.xml, no shared
// memory), and nothing touches the machine's own interfaces.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "../e2e/run.hpp"
#include "netns.hpp"
#include "process.hpp"

namespace cl = continuum::launch;
namespace fs = std::filesystem;

using continuum::test::bin;
using continuum::test::run;
using continuum::test::source;
using continuum::test::TestNetwork;
using nlohmann::json;

namespace {

const std::vector<std::string> kAgents{"agent1", "agent2", "agent3", "agent4", "agent5"};

std::vector<std::string> roles(bool discovery) {
  std::vector<std::string> r{"launch", "sim", "monitor"};
  r.insert(r.end(), kAgents.begin(), kAgents.end());
  if (discovery) r.push_back("discovery");
  return r;
}

// Flies config/five_agent.yaml across the namespaces; returns the launcher's JSON.
json fly(const TestNetwork& net, bool discovery, const std::vector<std::string>& extra = {}) {
  std::vector<std::string> argv{bin("continuum-launch"),
                                source("config/five_agent.yaml"),
                                "--json",
                                "--netns",
                                net.prefix(),
                                "--dds-profile",
                                source("config/dds_multihost.xml"),
                                "--timeout",
                                "300"};
  if (discovery) argv.push_back("--discovery-server");
  argv.insert(argv.end(), extra.begin(), extra.end());
  const auto r = run(argv, 400);
  const std::string tail = r.err.substr(r.err.size() > 6000 ? r.err.size() - 6000 : 0);
  EXPECT_EQ(r.status, 0) << tail;
  try {
    return json::parse(r.out);
  } catch (const json::exception& e) {
    ADD_FAILURE() << "stdout is not JSON: " << e.what() << "\n" << tail;
    return json::object();
  }
}

void expect_held_with_traffic(const json& j, const TestNetwork& net) {
  ASSERT_TRUE(j.contains("monitor") && j["monitor"].is_object()) << j.dump(2);
  EXPECT_EQ(j["outcome"], "flight_ended");
  EXPECT_TRUE(j["monitor"]["held"].get<bool>());
  for (const char* c : {"containment", "collision", "local_deviation", "global_deviation"}) {
    EXPECT_TRUE(j["monitor"]["constraints"][c]["held"].get<bool>()) << c;
    EXPECT_GT(j["monitor"]["constraints"][c]["worst_margin_m"].get<double>(), 0.0) << c;
  }
  for (const auto& [name, how] : j["processes"].items())
    EXPECT_EQ(how, "exited with status 0") << name;
  // Each agent got its sensor frames (400 Hz over ~38 s of simulated time,
  // well over 1 MB) through its own eth0, and the sim got every command.
  for (const auto& a : kAgents) EXPECT_GT(net.rx_bytes(a), 1'000'000) << a;
  EXPECT_GT(net.rx_bytes("sim"), 5'000'000);
  EXPECT_GT(net.rx_bytes("monitor"), 500'000);
}

class MultiHost : public ::testing::Test {
 protected:
  void SetUp() override {
    const std::string why = TestNetwork::unavailable_reason();
    if (!why.empty()) GTEST_SKIP() << "cannot create network namespaces: " << why;
  }
};

}  // namespace

TEST_F(MultiHost, FiveAgentFlightOverUdpMulticastDiscovery) {
  TestNetwork net(roles(false), true);
  const json j = fly(net, false);
  expect_held_with_traffic(j, net);
}

// DDS Security across the namespaces: authenticated, access-controlled and
// encrypted over UDP (a PKI made by the launcher for the run; docs/security.md).
// The launcher restarts a process whose secured pair never authenticates
// (docs/security.md).
TEST_F(MultiHost, FiveAgentSecuredFlightOverUdp) {
  TestNetwork net(roles(false), true);
  const json j = fly(net, false, {"--secure"});
  expect_held_with_traffic(j, net);
}

TEST_F(MultiHost, FiveAgentFlightWithDiscoveryServer) {
  // No multicast crosses this bridge: simple discovery cannot work here (the
  // launcher gives up after 60 s with exit 4, measured), so the flight proves
  // the team found itself through the server.
  TestNetwork net(roles(true), false);
  const json j = fly(net, true);
  expect_held_with_traffic(j, net);
  ASSERT_TRUE(j["processes"].contains("discovery")) << j["processes"].dump();
  // Every participant's announcements and endpoints went through the server
  // (about 130 kB in a five-agent flight).
  EXPECT_GT(net.rx_bytes("discovery"), 20'000);
}

// Issue 13: a generated 50-agent team, every process in a network namespace
// of its own (53 hosts and the server), found through the discovery server
// over a bridge that forwards no multicast, flies a short plan in lockstep
// through the setpoint interface.
TEST_F(MultiHost, FiftyAgentsAcrossNamespacesThroughTheDiscoveryServer) {
  constexpr int kAgents = 50;
  std::vector<std::string> r{"launch", "sim", "monitor", "discovery"};
  for (int i = 1; i <= kAgents; ++i) r.push_back("agent" + std::to_string(i));
  TestNetwork net(r, false);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("continuum-multihost-50-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string team = (dir / "team50.yaml").string();
  const auto g = run({bin("continuum-team"), "generate", "--agents", std::to_string(kAgents),
                      "--follower-mode", "global", "--spacing", "2", "-o", team});
  ASSERT_EQ(g.status, 0) << g.err;
  const auto f = run({bin("continuum-launch"), team, "--json", "--netns", net.prefix(),
                      "--dds-profile", source("config/dds_multihost.xml"), "--discovery-server",
                      "--timeout", "400", "--set", "vehicle.interface=setpoint", "--set",
                      "plan.waypoints=[{scale: 1.0}, {scale: 0.9, hold: 1.0}]", "--set",
                      "plan.segment_duration=4"},
                     500);
  std::filesystem::remove_all(dir);
  const std::string tail = f.err.substr(f.err.size() > 6000 ? f.err.size() - 6000 : 0);
  EXPECT_EQ(f.status, 0) << tail;
  const json j = json::parse(f.out, nullptr, false);
  ASSERT_TRUE(j.is_object() && j.contains("monitor")) << f.out << tail;
  EXPECT_EQ(j["outcome"], "flight_ended");
  ASSERT_TRUE(j["startup"]["all_matched_s"].is_number()) << j["startup"].dump(2);
  std::printf("50 agents in namespaces: every agent matched after %.2f s, %.3fx real time\n",
              j["startup"]["all_matched_s"].get<double>(), j.value("real_time_factor", 0.0));
  EXPECT_TRUE(j["monitor"]["held"].get<bool>()) << j["monitor"]["reason"];
  for (const char* c : {"containment", "collision", "local_deviation", "global_deviation"})
    EXPECT_TRUE(j["monitor"]["constraints"][c]["held"].get<bool>()) << c;
  int agents = 0;
  for (const auto& [name, how] : j["processes"].items()) {
    EXPECT_EQ(how, "exited with status 0") << name;
    agents += name.rfind("agent ", 0) == 0;
  }
  EXPECT_EQ(agents, kAgents);
  // Each vehicle's odometry reached its agent through its own eth0, and every
  // participant's discovery went through the server.
  for (int i = 1; i <= kAgents; ++i)
    EXPECT_GT(net.rx_bytes("agent" + std::to_string(i)), 50'000) << i;
  EXPECT_GT(net.rx_bytes("discovery"), 100'000);
}

// docs/deploy.md's two-machine procedure, with two namespaces for the two
// machines and every command typed as there (ip netns exec in front): host A
// runs the simulator, the monitor and, once the monitor is ready, the
// MissionCommand (continuum-launch --mission-only); host B the five agents.
TEST_F(MultiHost, TwoHostsStartedByHandAsInTheDeployGuide) {
  TestNetwork net({"hostA", "hostB"}, true);
  auto lock = cl::DomainLock::acquire_any(static_cast<std::uint64_t>(::getpid()));
  ASSERT_TRUE(lock);
  const fs::path dir =
      fs::temp_directory_path() / ("continuum-twohost-" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string summary = (dir / "monitor.json").string(), ready = (dir / "ready").string();
  auto cmd = [&](const std::string& host, std::vector<std::string> argv) {
    std::vector<std::string> out{"/usr/sbin/ip", "netns", "exec", net.prefix() + "-" + host};
    argv[0] = bin(argv[0]);
    out.insert(out.end(), argv.begin(), argv.end());
    for (const std::string& a : {std::string("--domain"), std::to_string(lock->id()),
                                 std::string("--dds-profile"), source("config/dds_multihost.xml")})
      out.push_back(a);
    return out;
  };
  const std::string cfg = source("config/five_agent.yaml");
  cl::Team team(STDERR_FILENO, STDERR_FILENO);
  std::vector<cl::Child*> agents;
  cl::Child& sim = team.spawn(
      {"sim", cmd("hostA", {"continuum-sim", "--config", cfg, "--truth-readers", "1"}), {}});
  for (int id = 1; id <= 5; ++id)
    agents.push_back(
        &team.spawn({"agent " + std::to_string(id),
                     cmd("hostB", {"continuum-agent", "--id", std::to_string(id), "--config", cfg}),
                     {}}));
  cl::Child& monitor = team.spawn({"monitor",
                                   cmd("hostA", {"continuum-monitor", "--config", cfg, "--no-live",
                                                 "--json-file", summary, "--ready-file", ready}),
                                   {}});
  const auto ready_by = cl::Clock::now() + std::chrono::seconds(60);
  while (!fs::exists(ready) && cl::Clock::now() < ready_by && monitor.running())
    team.step(std::chrono::milliseconds(20));
  ASSERT_TRUE(fs::exists(ready)) << "the monitor did not match the team across the two hosts";
  cl::Child& mission =
      team.spawn({"mission", cmd("hostA", {"continuum-launch", cfg, "--mission-only"}), {}});
  team.wait_all({&monitor}, cl::Clock::now() + std::chrono::seconds(300));
  team.stop({&mission}, SIGINT, std::chrono::seconds(5));
  team.stop({&sim}, SIGTERM, std::chrono::seconds(5));
  team.stop(agents, SIGTERM, std::chrono::seconds(5));

  EXPECT_EQ(monitor.status().describe(), "exited with status 0");
  for (cl::Child* c : std::vector<cl::Child*>{&sim, &mission})
    EXPECT_EQ(c->status().describe(), "exited with status 0") << c->name();
  for (cl::Child* c : agents)
    EXPECT_EQ(c->status().describe(), "exited with status 0") << c->name();
  std::ifstream in(summary);
  const json j = json::parse(in);
  EXPECT_TRUE(j["held"].get<bool>());
  for (const char* c : {"containment", "collision", "local_deviation", "global_deviation"})
    EXPECT_TRUE(j["constraints"][c]["held"].get<bool>()) << c;
  // Host B's only way to the simulator is its eth0.
  EXPECT_GT(net.rx_bytes("hostB"), 5'000'000);
  fs::remove_all(dir);
}
