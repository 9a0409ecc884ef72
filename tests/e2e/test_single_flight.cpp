// The paper's single-vehicle square, flown by separate simulator and agent
// processes over DDS in lockstep: it must complete, and two runs with the same
// seed must give the same flight figures.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "recorded.hpp"
#include "run.hpp"

using continuum::test::bin;
using continuum::test::run;
using continuum::test::source;
using nlohmann::json;

namespace {

json launch(const std::vector<std::string>& extra = {}) {
  std::vector<std::string> argv{bin("continuum-launch"), source("config/single_square.yaml"),
                                "--json"};
  argv.insert(argv.end(), extra.begin(), extra.end());
  const auto r = run(argv, 300);
  EXPECT_EQ(r.status, 0) << r.err;
  try {
    return json::parse(r.out);
  } catch (const json::exception& e) {
    ADD_FAILURE() << "stdout is not JSON: " << e.what() << "\n" << r.out << "\n" << r.err;
    return json::object();
  }
}

/// Wall-clock figures differ from run to run by nature; everything else must not.
json deterministic_part(json j) {
  // startup, resources: the launcher's wall-clock times until the team had
  // matched, and the CPU time and memory each process used.
  for (const char* k :
       {"wall_time_s", "real_time_factor", "domain", "processes", "startup", "resources"})
    j.erase(k);
  if (j.contains("sim")) {
    j["sim"].erase("wall_time_s");
    j["sim"].erase("real_time_factor");
    j["sim"].erase("tick_roundtrip_us");
  }
  if (j.contains("monitor")) j["monitor"].erase("wall_time_s");
  return j;
}

}  // namespace

TEST(SingleVehicleFlight, CompletesOverDdsAndRepeatsBitForBit) {
  const json a = launch();
  ASSERT_TRUE(a.contains("agents")) << a.dump(2);
  const json& dev = a["agents"]["1"]["local_deviation"];
  for (const char* k : {"mean", "std", "max"}) ASSERT_TRUE(dev.contains(k)) << a.dump(2);
  EXPECT_GT(a["sim_time_s"].get<double>(), 15.0);  // take-off, 4 x 3.75 s square, landing
  EXPECT_GT(dev["mean"].get<double>(), 0.0);
  EXPECT_LT(dev["max"].get<double>(), 0.40);  // within the paper's delta
  EXPECT_GT(a["real_time_factor"].get<double>(), 0.0);
  const json b = launch();
  EXPECT_EQ(deterministic_part(a).dump(), deterministic_part(b).dump());
  continuum::test::expect_as_recorded(a, "single_square");
}

TEST(SingleVehicleFlight, DifferentSeedGivesDifferentFlight) {
  const json a = launch({"--set", "simulation.seed=7"});
  const json b = launch({"--set", "simulation.seed=8"});
  ASSERT_TRUE(a.contains("agents") && b.contains("agents"));
  EXPECT_NE(a["agents"]["1"]["local_deviation"].dump(), b["agents"]["1"]["local_deviation"].dump());
}

TEST(SingleVehicleFlight, BadConfigExitsTwoWithNothingStarted) {
  const auto r =
      run({bin("continuum-launch"), source("config/single_square.yaml"), "--set", "team.delta=-1"});
  EXPECT_EQ(r.status, 2) << r.err;
  EXPECT_NE(r.err.find("delta"), std::string::npos) << r.err;
}
