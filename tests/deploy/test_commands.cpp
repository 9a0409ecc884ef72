// The launcher's command lines for --netns and --discovery-server, without
// running anything (continuum_launchlib is DDS-free).
#include <gtest/gtest.h>

#include "continuum/config.hpp"
#include "launcher.hpp"

namespace cl = continuum::launch;

namespace {

continuum::TeamConfig five() {
  return continuum::load_team_config(std::string(CONTINUUM_SOURCE_DIR) + "/config/five_agent.yaml",
                                     {});
}

const cl::RunFiles kFiles{"/t/sim.json", "/t/mon.json", "", "/t/ready", ""};

bool has_env(const cl::SpawnOptions& s, const std::string& e) {
  return std::find(s.env.begin(), s.env.end(), e) != s.env.end();
}

}  // namespace

TEST(DeployCommands, NetnsWrapsEveryChildInItsOwnNamespace) {
  cl::Options opt;
  opt.config = "team.yaml";
  opt.netns = "fleet";
  cl::Deployment dep;
  dep.ip_exe = "/usr/sbin/ip";
  const auto cmds = cl::team_commands(opt, five(), "/bin", 9, "/p.xml", kFiles, false, dep);
  ASSERT_EQ(cmds.size(), 7u);
  const std::vector<std::string> ns{"fleet-sim",    "fleet-agent1", "fleet-agent2", "fleet-agent3",
                                    "fleet-agent4", "fleet-agent5", "fleet-monitor"};
  for (std::size_t i = 0; i < cmds.size(); ++i) {
    const auto& a = cmds[i].argv;
    ASSERT_GE(a.size(), 5u);
    EXPECT_EQ(std::vector<std::string>(a.begin(), a.begin() + 4),
              (std::vector<std::string>{"/usr/sbin/ip", "netns", "exec", ns[i]}));
    EXPECT_EQ(a[4].rfind("/bin/continuum-", 0), 0u) << a[4];
  }
  EXPECT_EQ(cmds[3].argv[5], "--id");
  EXPECT_EQ(cmds[3].argv[6], "3");
  EXPECT_EQ(cl::netns_roles(opt, five()),
            (std::vector<std::string>{"launch", "sim", "monitor", "agent1", "agent2", "agent3",
                                      "agent4", "agent5"}));
  EXPECT_EQ(cl::netns_path("fleet-sim"), "/run/netns/fleet-sim");
}

TEST(DeployCommands, DiscoveryServerFirstAndEveryTeamProcessItsClient) {
  cl::Options opt;
  opt.config = "team.yaml";
  opt.discovery_server = true;
  cl::Deployment dep;
  dep.discovery_exe = "/usr/bin/fast-discovery-server";
  dep.discovery_address = "127.0.0.1";
  dep.discovery_port = 40123;
  const auto cmds = cl::team_commands(opt, five(), "/bin", 9, "/p.xml", kFiles, false, dep);
  ASSERT_EQ(cmds.size(), 8u);
  EXPECT_EQ(cmds[0].name, "discovery");
  EXPECT_EQ(cmds[0].argv, (std::vector<std::string>{"/usr/bin/fast-discovery-server", "-i", "0",
                                                    "-l", "127.0.0.1", "-p", "40123"}));
  EXPECT_FALSE(has_env(cmds[0], "ROS_DISCOVERY_SERVER=127.0.0.1:40123"));
  for (std::size_t i = 1; i < cmds.size(); ++i)
    EXPECT_TRUE(has_env(cmds[i], "ROS_DISCOVERY_SERVER=127.0.0.1:40123")) << cmds[i].name;
  EXPECT_EQ(cl::netns_roles(opt, five()).back(), "discovery");
  // With the server's own profile (config/dds_discovery_server.xml): -x FILE.
  dep.discovery_profile = "/c/dds_discovery_server.xml";
  EXPECT_EQ(
      cl::team_commands(opt, five(), "/bin", 9, "/p.xml", kFiles, false, dep)[0].argv,
      (std::vector<std::string>{"/usr/bin/fast-discovery-server", "-i", "0", "-l", "127.0.0.1",
                                "-p", "40123", "-x", "/c/dds_discovery_server.xml"}));
}

TEST(DeployCommands, ProbeFindsAFreeLoopbackPort) {
  std::string addr, err;
  int port = 0;
  ASSERT_TRUE(cl::probe_discovery_endpoint("", addr, port, &err)) << err;
  EXPECT_EQ(addr, "127.0.0.1");
  EXPECT_GT(port, 0);
  EXPECT_FALSE(cl::probe_discovery_endpoint("/no/such/netns", addr, port, &err));
  EXPECT_NE(err.find("/no/such/netns"), std::string::npos) << err;
}

TEST(DeployCommands, MonitorLiveRowsGoToALiveMonitorOnly) {
  cl::Options opt;
  opt.config = "team.yaml";
  opt.monitor_live_rows = 12;
  const auto live = cl::team_commands(opt, five(), "/bin", 9, "/p.xml", kFiles, true, {});
  const auto& mon = live.back().argv;
  ASSERT_EQ(live.back().name, "monitor");
  const auto at = std::find(mon.begin(), mon.end(), "--live-rows");
  ASSERT_NE(at, mon.end());
  ASSERT_NE(at + 1, mon.end());
  EXPECT_EQ(*(at + 1), "12");
  EXPECT_NE(std::find(mon.begin(), mon.end(), "--live"), mon.end());
  // Without the terminal the monitor draws no live view to size.
  const auto quiet = cl::team_commands(opt, five(), "/bin", 9, "/p.xml", kFiles, false, {});
  EXPECT_EQ(std::find(quiet.back().argv.begin(), quiet.back().argv.end(), "--live-rows"),
            quiet.back().argv.end());
}

TEST(DeployCommands, NetnsHostsGroupTheAgentsInConfigOrder) {
  cl::Options opt;
  opt.config = "team.yaml";
  opt.netns = "fleet";
  opt.netns_hosts = 2;
  cl::Deployment dep;
  dep.ip_exe = "/usr/sbin/ip";
  const auto cmds = cl::team_commands(opt, five(), "/bin", 9, "/p.xml", kFiles, false, dep);
  ASSERT_EQ(cmds.size(), 7u);
  const std::vector<std::string> ns{"fleet-sim",   "fleet-host1", "fleet-host1",  "fleet-host1",
                                    "fleet-host2", "fleet-host2", "fleet-monitor"};
  for (std::size_t i = 0; i < cmds.size(); ++i) EXPECT_EQ(cmds[i].argv.at(3), ns[i]) << i;
  EXPECT_EQ(cl::netns_roles(opt, five()),
            (std::vector<std::string>{"launch", "sim", "monitor", "host1", "host2"}));
  // 100 agents on 4 hosts: 25 each; more hosts than agents: one each.
  for (std::size_t i = 0; i < 100; ++i)
    EXPECT_EQ(cl::agent_netns_role(static_cast<int>(i) + 1, i, 100, 4),
              "host" + std::to_string(i / 25 + 1));
  EXPECT_EQ(cl::agent_netns_role(3, 2, 3, 8), "host3");
  EXPECT_EQ(cl::agent_netns_role(7, 2, 3, 0), "agent7");
}
