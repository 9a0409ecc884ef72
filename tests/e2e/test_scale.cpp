// Issue 26's scale test: a generated 100-agent team with local followers
// (hex layout), every agent its own process, launched as a new user would,
// with no discovery flag: the launcher must choose the discovery server
// itself, every agent match, the team fly a short plan in lockstep through
// the setpoint interface and hold every constraint, every process exit 0, and
// nothing of the run be left running.
#include <gtest/gtest.h>

#include <dirent.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "run.hpp"

using continuum::test::bin;
using continuum::test::run;
using nlohmann::json;

namespace {

// Live processes whose command line holds `needle` (this test's own excepted).
std::vector<std::string> processes_with(const std::string& needle) {
  std::vector<std::string> found;
  DIR* proc = ::opendir("/proc");
  if (!proc) return found;
  const std::string self = std::to_string(::getpid());
  while (const dirent* e = ::readdir(proc)) {
    const std::string pid = e->d_name;
    if (pid.find_first_not_of("0123456789") != std::string::npos || pid == self) continue;
    std::ifstream in("/proc/" + pid + "/cmdline", std::ios::binary);
    std::string cmd((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    for (char& c : cmd)
      if (c == '\0') c = ' ';
    if (cmd.find(needle) != std::string::npos) found.push_back(pid + ": " + cmd);
  }
  ::closedir(proc);
  return found;
}

}  // namespace

TEST(Scale, HundredLocalFollowersWithNoDiscoveryFlagHoldEveryConstraint) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("continuum-e2e-scale-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string team = (dir / "team100.yaml").string();
  const auto g = run({bin("continuum-team"), "generate", "--agents", "100", "--dimension", "2",
                      "--layout", "hex", "--follower-mode", "local", "-o", team});
  ASSERT_EQ(g.status, 0) << g.err;
  // A short plan: the generated plan's first contraction (to its lambda_min
  // limit) in 2 s and a short hold. A wall-clock liveliness lease of 0.5 s
  // expires for live teammates when a hundred processes share two loaded
  // cores; lockstep figures do not depend on it.
  const auto f =
      run({bin("continuum-launch"), team, "--json", "--no-monitor-live", "--timeout", "400",
           "--set", "vehicle.interface=setpoint", "--set", "faults.liveliness_lease=5", "--set",
           "plan.waypoints=[{scale: 1.0}, {scale: 0.996, hold: 0.5}]", "--set",
           "plan.segment_duration=2"},
          500);
  std::filesystem::remove_all(dir);
  // The launcher's own lines say who was missing; the discovery server's
  // errors at teardown would fill any tail of the whole stderr.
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
  EXPECT_NE(f.err.find("continuum-launch: discovery: discovery server (100 agents, more than 20)"),
            std::string::npos)
      << tail;
  const json j = json::parse(f.out, nullptr, false);
  ASSERT_TRUE(j.is_object() && j.contains("monitor") && j.contains("startup")) << f.out << tail;
  EXPECT_EQ(j["discovery"]["mode"], "server");
  EXPECT_EQ(j["discovery"]["requested"], "auto");

  EXPECT_EQ(j["outcome"], "flight_ended");
  ASSERT_TRUE(j["startup"]["all_matched_s"].is_number()) << j["startup"].dump(2);
  ASSERT_TRUE(j["monitor"].is_object() && j["sim"].is_object()) << tail;
  std::printf("100 agents: every agent matched after %.2f s, %.3fx real time\n",
              j["startup"]["all_matched_s"].get<double>(), j["sim"].value("real_time_factor", 0.0));
  const json& mon = j["monitor"];
  EXPECT_TRUE(mon["held"].get<bool>()) << mon["reason"];
  for (const char* c : {"containment", "collision", "local_deviation", "global_deviation"})
    EXPECT_TRUE(mon["constraints"][c]["held"].get<bool>()) << c << ": " << mon["constraints"][c];
  EXPECT_GT(mon["samples"].get<int>(), 0);
  EXPECT_EQ(mon["lost_agents"], json::object());
  EXPECT_EQ(mon["agents"].size(), 100u);
  int agents = 0;
  for (const auto& [name, how] : j["processes"].items()) {
    EXPECT_EQ(how, "exited with status 0") << name;
    agents += name.rfind("agent ", 0) == 0;
  }
  EXPECT_EQ(agents, 100);
  EXPECT_TRUE(j["processes"].contains("discovery"));
  EXPECT_EQ(j["sim"]["vehicle_interface"], "setpoint");
  EXPECT_EQ(j["sim"]["crashes"], json::array());

  // Nothing of the run is left: no process on its domain.
  ASSERT_TRUE(j["domain"].is_number());
  const auto left = processes_with("--domain " + std::to_string(j["domain"].get<int>()) + " ");
  EXPECT_TRUE(left.empty()) << left.size() << " left, e.g. " << left.front();
}
