// Issue 26: a generated team of local followers across four "hosts" - four
// network namespaces sharing the agents (--netns-hosts 4), the simulator, the
// monitor, the launcher and the discovery server each in a namespace of its
// own, joined by a bridge that forwards no multicast - launched with no
// discovery flag, flies a short plan in lockstep through the setpoint
// interface and holds. 100 agents here (label `scale`); bench/scale's
// bench_scale_netns flies 200 (JSON). Root only; skips otherwise.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "../e2e/run.hpp"
#include "netns.hpp"

namespace fs = std::filesystem;

using continuum::test::bin;
using continuum::test::run;
using continuum::test::source;
using continuum::test::TestNetwork;
using nlohmann::json;

TEST(ScaleNetns, HundredLocalFollowersOnFourHostsWithNoDiscoveryFlagHold) {
  if (const std::string why = TestNetwork::unavailable_reason(); !why.empty())
    GTEST_SKIP() << "cannot create network namespaces: " << why;
  constexpr int kAgents = 100, kHosts = 4;
  TestNetwork net({"launch", "sim", "monitor", "discovery", "host1", "host2", "host3", "host4"},
                  false);
  const fs::path dir =
      fs::temp_directory_path() / ("continuum-scale-netns-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string team = (dir / "team.yaml").string();
  const auto g =
      run({bin("continuum-team"), "generate", "--agents", std::to_string(kAgents), "--dimension",
           "2", "--layout", "hex", "--follower-mode", "local", "-o", team});
  ASSERT_EQ(g.status, 0) << g.err;
  // As tests/e2e/test_scale.cpp: a short plan, a liveliness lease a loaded
  // machine cannot break (lockstep figures do not depend on it).
  const auto f = run({bin("continuum-launch"),
                      team,
                      "--json",
                      "--no-monitor-live",
                      "--netns",
                      net.prefix(),
                      "--netns-hosts",
                      std::to_string(kHosts),
                      "--dds-profile",
                      source("config/dds_multihost.xml"),
                      "--timeout",
                      "400",
                      "--set",
                      "vehicle.interface=setpoint",
                      "--set",
                      "faults.liveliness_lease=5",
                      "--set",
                      "plan.waypoints=[{scale: 1.0}, {scale: 0.996, hold: 0.5}]",
                      "--set",
                      "plan.segment_duration=2"},
                     500);
  fs::remove_all(dir);
  std::string tail;
  {
    std::istringstream in(f.err);
    for (std::string line; std::getline(in, line);)
      if (line.find("continuum-launch:") != std::string::npos ||
          line.find("[monitor]") != std::string::npos)
        tail += line + "\n";
    if (tail.size() > 6000) tail = tail.substr(tail.size() - 6000);
  }
  EXPECT_EQ(f.status, 0) << tail;
  const json j = json::parse(f.out, nullptr, false);
  ASSERT_TRUE(j.is_object() && j.contains("monitor")) << f.out << tail;
  EXPECT_EQ(j["discovery"]["mode"], "server");
  EXPECT_EQ(j["outcome"], "flight_ended");
  ASSERT_TRUE(j["startup"]["all_matched_s"].is_number()) << j["startup"].dump(2);
  ASSERT_TRUE(j["monitor"].is_object() && j["sim"].is_object()) << tail;
  std::printf("%d agents on %d hosts: every agent matched after %.2f s, %.3fx real time\n", kAgents,
              kHosts, j["startup"]["all_matched_s"].get<double>(),
              j["sim"].value("real_time_factor", 0.0));
  EXPECT_TRUE(j["monitor"]["held"].get<bool>()) << j["monitor"]["reason"];
  for (const char* c : {"containment", "collision", "local_deviation", "global_deviation"})
    EXPECT_TRUE(j["monitor"]["constraints"][c]["held"].get<bool>()) << c;
  EXPECT_EQ(j["monitor"]["lost_agents"], json::object());
  int agents = 0;
  for (const auto& [name, how] : j["processes"].items()) {
    EXPECT_EQ(how, "exited with status 0") << name;
    agents += name.rfind("agent ", 0) == 0;
  }
  EXPECT_EQ(agents, kAgents);
  // Every host's vehicles got their frames over its eth0, and discovery
  // crossed the bridge to the server.
  for (int h = 1; h <= kHosts; ++h)
    EXPECT_GT(net.rx_bytes("host" + std::to_string(h)), 1'000'000) << h;
  EXPECT_GT(net.rx_bytes("discovery"), 100'000);
}
