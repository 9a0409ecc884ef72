// continuum-agent --matched-file (the discovery benchmark's end point) and the
// --dds-profile flag every DDS program takes.
#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "../e2e/run.hpp"
#include "process.hpp"

namespace cl = continuum::launch;
namespace fs = std::filesystem;
using continuum::test::bin;
using continuum::test::run;
using continuum::test::source;
using nlohmann::json;

namespace {

class Matched : public ::testing::Test {
 protected:
  void SetUp() override {
    dir = fs::temp_directory_path() / ("continuum-matched-" + std::to_string(::getpid()));
    fs::remove_all(dir);
    fs::create_directories(dir);
    // A domain of our own, locked the way continuum-launch locks one.
    lock = cl::DomainLock::acquire_any(static_cast<std::uint64_t>(::getpid()));
    ASSERT_TRUE(lock) << "no free DDS domain";
  }
  void TearDown() override {
    // SIGTERM, as the launcher does: a killed process leaves its shared-memory files behind.
    std::vector<cl::Child*> all;
    for (auto& c : team->children()) all.push_back(c.get());
    team->stop(all, SIGTERM, std::chrono::seconds(5));
    team.reset();
    fs::remove_all(dir);
  }
  std::string file(int id) const { return (dir / (std::to_string(id) + ".json")).string(); }
  void start(int id, const std::vector<std::string>& extra = {}) {
    std::vector<std::string> argv{bin("continuum-agent"),
                                  "--id",
                                  std::to_string(id),
                                  "--config",
                                  source("config/five_agent.yaml"),
                                  "--set",
                                  "team.follower_mode=local",
                                  "--domain",
                                  std::to_string(lock->id()),
                                  "--dds-profile",
                                  source("config/dds_localhost.xml"),
                                  "--matched-file",
                                  file(id)};
    argv.insert(argv.end(), extra.begin(), extra.end());
    team->spawn({"agent " + std::to_string(id), argv, {}});
  }
  /// Pumps the agents' output until the file exists or `limit` passes.
  bool wait_for(const std::string& f, std::chrono::milliseconds limit) {
    const auto end = cl::Clock::now() + limit;
    while (cl::Clock::now() < end) {
      if (fs::exists(f)) return true;
      team->step(std::chrono::milliseconds(10));
    }
    return fs::exists(f);
  }

  fs::path dir;
  std::optional<cl::DomainLock> lock;
  std::unique_ptr<cl::Team> team = std::make_unique<cl::Team>(STDERR_FILENO, STDERR_FILENO);
};

json read(const std::string& f) {
  std::ifstream in(f);
  return json::parse(in);
}

}  // namespace

TEST_F(Matched, FollowerReportsOnlyOnceEveryInNeighbourIsMatched) {
  // Follower 4 listens to 1, 3 and 5, and to leader 2 for the lost-leader
  // rule (a lockstep input too): with any of them missing it must not report.
  start(4);
  start(5);
  EXPECT_FALSE(wait_for(file(4), std::chrono::milliseconds(1500)));
  start(1);
  start(3);
  EXPECT_FALSE(wait_for(file(4), std::chrono::milliseconds(1500)));
  start(2);
  ASSERT_TRUE(wait_for(file(4), std::chrono::seconds(20)));
  const json j = read(file(4));
  EXPECT_EQ(j["id"], 4);
  EXPECT_EQ(j["in_neighbour_readers"], 3);
  EXPECT_GT(j["matched_monotonic_s"].get<double>(), j["started_monotonic_s"].get<double>());
  EXPECT_GT(j["matched_unix_s"].get<double>(), 1.7e9);
  // A leader has no in-neighbour; it reports once the other leaders matched.
  ASSERT_TRUE(wait_for(file(1), std::chrono::seconds(5)));
  EXPECT_EQ(read(file(1))["in_neighbour_readers"], 0);
}

// continuum-launch's agents: matched also needs the simulator's link to the
// vehicle, so that a pair that never authenticates (docs/security.md) shows.
TEST_F(Matched, WithNeedsVehicleAnAgentReportsOnlyOnceTheSimulatorIsThere) {
  start(1, {"--matched-needs-vehicle"});
  start(2);
  start(3);
  ASSERT_TRUE(wait_for(file(2), std::chrono::seconds(20)));  // the leaders matched each other
  EXPECT_FALSE(wait_for(file(1), std::chrono::milliseconds(1500)));
  team->spawn({"sim",
               {bin("continuum-sim"), "--config", source("config/five_agent.yaml"), "--set",
                "team.follower_mode=local", "--domain", std::to_string(lock->id()), "--dds-profile",
                source("config/dds_localhost.xml")},
               {}});
  ASSERT_TRUE(wait_for(file(1), std::chrono::seconds(20)));
  EXPECT_EQ(read(file(1))["id"], 1);
}

TEST(DdsProfileFlag, EveryProgramRefusesAMissingOrMalformedProfile) {
  const fs::path bad =
      fs::temp_directory_path() / ("continuum-bad-" + std::to_string(::getpid()) + ".xml");
  std::ofstream(bad) << "<dds><profiles><participant";
  const std::string cfg = source("config/five_agent.yaml");
  for (const std::string prog : {"continuum-sim", "continuum-agent", "continuum-monitor"}) {
    std::vector<std::string> base{bin(prog), "--config", cfg};
    if (prog == "continuum-agent") base.insert(base.end(), {"--id", "1"});
    for (const std::string& p : {std::string("/no/such/profile.xml"), bad.string()}) {
      auto argv = base;
      argv.insert(argv.end(), {"--dds-profile", p});
      const auto r = run(argv, 30);
      EXPECT_EQ(r.status, 2) << prog << " " << p << "\n" << r.err;
      EXPECT_NE(r.err.find(p), std::string::npos) << prog << ": " << r.err;
    }
    const auto h = run({bin(prog), "--help"}, 30);
    EXPECT_EQ(h.status, 0);
    EXPECT_NE(h.out.find("--dds-profile"), std::string::npos) << prog;
  }
  fs::remove(bad);
}
