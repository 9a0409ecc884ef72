// The onboard guard's rule with fabricated positions and times.
#include "continuum/agent/guard.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "continuum/config.hpp"

using continuum::agent::Guard;

namespace {

continuum::TeamConfig team(bool enabled) {
  const std::string text = R"(
team: {dimension: 2, epsilon: 0.28, delta: 0.4, altitude: 1.5}
agents:
  - {id: 1, role: leader, position: [-2.36, -1.3625]}
  - {id: 2, role: leader, position: [2.36, -1.3625]}
  - {id: 3, role: leader, position: [0.0, 2.7251]}
  - {id: 4, role: follower, position: [-0.8638, -0.4987], neighbors: [1, 3, 5]}
  - {id: 5, role: follower, position: [0.8638, -0.4987], neighbors: [2, 3, 4]}
plan:
  waypoints: [{scale: 1.0}, {scale: 1.0, translate: [2.0, 0.0]}]
guard: {enabled: )" + std::string(enabled ? "true" : "false") +
                           R"(, margin: 0.05}
)";
  return continuum::parse_team_config(continuum::yaml::load_string(text, "guard.yaml"));
}

Eigen::VectorXd v(double x, double y) { return Eigen::Vector2d(x, y); }

std::map<int, Eigen::VectorXd> leaders(double dx = 0.0) {
  return {{1, v(-2.36 + dx, -1.3625)}, {2, v(2.36 + dx, -1.3625)}, {3, v(dx, 2.7251)}};
}

}  // namespace

TEST(Guard, FollowerInsideAndApartDoesNotTrip) {
  Guard g(4, team(true));
  const auto r = g.check(0.0, v(-0.8638, -0.4987), leaders(), {{5, v(0.8638, -0.4987)}});
  EXPECT_NEAR(r.containment_margin_m, 0.8638 - 0.28, 1e-3);
  EXPECT_NEAR(r.separation_margin_m, 2 * 0.8638 - 0.56, 1e-9);
  EXPECT_FALSE(r.breach);
  EXPECT_FALSE(g.tripped());
}

TEST(Guard, BreachWithinTheMarginIsToleratedBeyondItTripsOnce) {
  Guard g(4, team(true));
  // Separation 2 eps - 0.04: a breach of 4 cm, inside the 5 cm margin.
  auto r = g.check(1.0, v(-0.8638, -0.4987), leaders(), {{5, v(-0.8638 + 0.52, -0.4987)}});
  EXPECT_NEAR(r.separation_margin_m, -0.04, 1e-9);
  EXPECT_FALSE(r.breach);
  r = g.check(1.1, v(-0.8638, -0.4987), leaders(), {{5, v(-0.8638 + 0.50, -0.4987)}});
  EXPECT_TRUE(r.breach);
  EXPECT_TRUE(r.trip);
  r = g.check(1.2, v(-0.8638, -0.4987), leaders(), {{5, v(-0.8638 + 0.50, -0.4987)}});
  EXPECT_TRUE(r.breach);
  EXPECT_FALSE(r.trip);  // the failsafe is taken once
  EXPECT_EQ(g.breaches(), 2u);
}

TEST(Guard, LeaderIsJudgedAgainstTheBoundingSimplexOfThePlanAtItsTime) {
  Guard g(1, team(true));
  // Leader 1 at its desired corner: D_l = 0.68 m inside the bounding triangle... the corner's
  // distance to the bounding facets is D_l.
  auto r = g.check(0.0, v(-2.36, -1.3625), {}, {});
  EXPECT_NEAR(r.containment_margin_m, 0.68, 1e-3);
  // Halfway along the translation (quintic: s = 0.5 at mid-segment) the corner is 1 m on.
  const double mid = 3.75 / 2.0;
  r = g.check(mid, v(-2.36 + 1.0, -1.3625), {}, {});
  EXPECT_NEAR(r.containment_margin_m, 0.68, 1e-3);
  // Left 0.75 m behind its moving corner along -y: outside by 0.07 m.
  r = g.check(mid, v(-2.36 + 1.0, -1.3625 - 0.75), {}, {});
  EXPECT_NEAR(r.containment_margin_m, -0.07, 1e-3);
  EXPECT_TRUE(r.trip);
}

TEST(Guard, DisabledCountsBreachesButNeverTrips) {
  Guard g(5, team(false));
  EXPECT_FALSE(g.enabled());
  // Follower 5 outside the leaders' triangle (below the base by 0.1 m).
  const auto r = g.check(0.0, v(0.0, -1.4625), leaders(), {});
  EXPECT_NEAR(r.containment_margin_m, -0.1 - 0.28, 1e-9);
  EXPECT_TRUE(r.breach);
  EXPECT_FALSE(r.trip);
  EXPECT_EQ(g.breaches(), 1u);
  // Without every leader heard, containment is not judged.
  EXPECT_TRUE(std::isinf(g.check(0.0, v(0.0, -1.4625), {{1, v(0, 0)}}, {}).containment_margin_m));
}
