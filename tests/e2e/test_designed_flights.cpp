// The designer's experiments (docs/theory.md section 9): each mission in
// config/missions/ is designed with `continuum-plan design`, checked with
// `continuum-plan check`, and flown in lockstep over DDS; the monitor must
// judge every constraint held.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "run.hpp"

using continuum::test::bin;
using continuum::test::run;
using continuum::test::source;
using nlohmann::json;

namespace {

struct Designed {
  json design;  // continuum-plan design --json
  json flight;  // continuum-launch --json
};

Designed design_and_fly(const std::string& mission) {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("continuum-e2e-designed-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string team = (dir / "team.yaml").string();
  Designed d;
  const auto r = run({bin("continuum-plan"), "design", source(mission), "-o", team, "--json"});
  EXPECT_EQ(r.status, 0) << r.out << r.err;
  d.design = json::parse(r.out, nullptr, false);
  const auto c = run({bin("continuum-plan"), "check", team, "--json"});
  EXPECT_EQ(c.status, 0) << c.out << c.err;  // check agrees with the designer
  const json cj = json::parse(c.out, nullptr, false);
  if (cj.is_object() && d.design.is_object()) {
    EXPECT_NEAR(cj.value("lambda_min", 0.0), d.design.value("lambda_min", 1.0), 1e-9);
    EXPECT_NEAR(cj.value("min_singular_value", 0.0), d.design.value("min_singular_value", 1.0),
                1e-6);
  }
  const auto f = run({bin("continuum-launch"), team, "--json"}, 600);
  const std::string tail = f.err.substr(f.err.size() > 6000 ? f.err.size() - 6000 : 0);
  EXPECT_EQ(f.status, 0) << tail;
  d.flight = json::parse(f.out, nullptr, false);
  std::filesystem::remove_all(dir);
  return d;
}

void expect_every_constraint_held(const json& j) {
  ASSERT_TRUE(j.is_object() && j.contains("monitor")) << j.dump(2);
  EXPECT_TRUE(j["monitor"]["held"].get<bool>()) << j["monitor"].dump(2);
  for (const char* c : {"containment", "collision", "local_deviation", "global_deviation"})
    EXPECT_TRUE(j["monitor"]["constraints"][c]["held"].get<bool>()) << c;
}

}  // namespace

TEST(DesignedFlight, PaperLocalFlightInWindHoldsEveryConstraint) {
  const Designed d = design_and_fly("config/missions/paper_local_wind.yaml");
  expect_every_constraint_held(d.flight);
  // The price: a larger formation (the paper's separation is 1.7276 m).
  EXPECT_GT(d.design.value("reference_separation_m", 0.0), 1.7276);
  EXPECT_GE(d.design.value("v_max_m_s", 0.0), 0.5);
}

TEST(DesignedFlight, ComposedShearRotationScaleHoldsEveryConstraint) {
  const Designed d = design_and_fly("config/missions/composed_manoeuvre.yaml");
  expect_every_constraint_held(d.flight);
  EXPECT_EQ(d.design.value("binding", ""), "theorem1");
}
