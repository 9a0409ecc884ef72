// The team generator (core/team_generator.hpp): weights positive and
// reproducing the reference, reachability, (I - W_FF) non-singular, Theorem 1
// for the generated plan, the paper's five, and every refusal.
#include <gtest/gtest.h>

#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <set>

#include "continuum/formation.hpp"
#include "continuum/local_comm.hpp"
#include "continuum/safety.hpp"
#include "continuum/team.hpp"
#include "continuum/team_generator.hpp"
#include "continuum/trajectory.hpp"
#include "team_fixtures.hpp"

namespace {

namespace tg = continuum::teamgen;
using continuum::AgentSpec;
using continuum::Role;

tg::Options opts(int n, int dim = 2) {
  tg::Options o;
  o.agents = n;
  o.dimension = dim;
  return o;
}

tg::Generated gen(const tg::Options& o) { return tg::generate(o, tg::command_line(o)); }

// Local mode: the graph is acyclic (each follower listens only to agents
// listed before it), the plan holds Theorem 1 with every follower's propagated
// bound, and the file says delta_local and the largest bound.
void expect_local_sound(const tg::Generated& g, const continuum::Formation& f) {
  const tg::Options& o = g.options;
  std::vector<int> order;
  for (const auto& a : g.config.agents) order.push_back(a.id);
  for (const auto& a : g.config.agents)
    for (int j : a.neighbors)
      EXPECT_LT(std::find(order.begin(), order.end(), j) - order.begin(),
                std::find(order.begin(), order.end(), a.id) - order.begin())
          << a.id << " listens to " << j << ", listed after it";
  const continuum::LocalTheorem1 t = continuum::local_theorem1(f, o.epsilon_m, o.delta_m);
  EXPECT_TRUE(t.feasible);
  const continuum::PlanTrajectory plan(g.config.plan, f);
  const double sigma = plan.min_singular_value().value;
  EXPECT_LE(t.lambda_min, sigma);
  EXPECT_DOUBLE_EQ(g.lambda_min, t.lambda_min);
  EXPECT_NEAR(g.sigma_min, sigma, 1e-9);
  // Amplification at most the value that fits at the plan's contraction.
  EXPECT_LE(g.team.max_amplification, continuum::largest_follower_amplification(t, sigma) + 1e-9);
  // On an acyclic graph with positive weights A_i <= depth_i + 1.
  EXPECT_GE(g.team.max_amplification, 2.0 - 1e-12);
  ASSERT_TRUE(g.config.team.delta_local_m.has_value());
  EXPECT_DOUBLE_EQ(*g.config.team.delta_local_m, o.delta_m);
  EXPECT_GE(g.config.team.delta_m, t.max_deviation_bound_m - 1e-12);
  EXPECT_LT(g.config.team.delta_m, t.max_deviation_bound_m + 1e-3);
  EXPECT_LE(g.plan_scale - g.lambda_min, o.plan == tg::PlanKind::kContract ? 0.0021 : 0.02);
  EXPECT_GE(t.requirements.size(), 1u);
}

// Everything a generated team must satisfy, whatever the options.
void expect_sound(const tg::Generated& g) {
  const tg::Options& o = g.options;
  const int n = o.dimension;
  ASSERT_EQ(static_cast<int>(g.config.agents.size()), o.agents);
  ASSERT_EQ(static_cast<int>(g.config.leader_ids().size()), n + 1);
  const continuum::Formation f(g.config);  // (I - W_FF) non-singular, or it throws
  std::map<int, Eigen::VectorXd> ref = f.reference_positions();
  for (const auto& [id, row] : f.weights()) {
    double sum = 0.0;
    Eigen::VectorXd r = Eigen::VectorXd::Zero(n);
    for (const auto& [j, w] : row) {
      EXPECT_GE(w, o.min_weight - 1e-12) << "w_" << id << "," << j;
      EXPECT_LE((ref[j] - ref[id]).norm(), o.comm_radius_m) << id << "->" << j;
      sum += w;
      r += w * ref[j];
    }
    EXPECT_NEAR(sum, 1.0, 1e-12);
    EXPECT_LT((r - ref[id]).norm(), 1e-9) << "follower " << id;  // r_i = sum w_ij r_j
  }
  // Every follower settles from the leaders alone: (I - W_FF)^-1 W_FL r_L = r_F.
  const auto settled = continuum::test::settled_followers(f, f.leading_simplex_reference());
  for (const auto& [id, r] : settled) EXPECT_LT((r - ref[id]).norm(), 1e-8) << id;
  // Reachability: breadth-first from the leaders over in-neighbour edges.
  std::set<int> reached(f.leader_ids().begin(), f.leader_ids().end());
  for (bool grew = true; grew;) {
    grew = false;
    for (const auto& [id, row] : f.weights())
      if (!reached.count(id))
        for (const auto& [j, w] : row)
          if (reached.count(j)) {
            reached.insert(id);
            grew = true;
            break;
          }
  }
  EXPECT_EQ(reached.size(), g.config.agents.size());
  if (o.follower_mode == continuum::FollowerMode::kLocal) {
    expect_local_sound(g, f);
    return;
  }
  // Theorem 1 for the generated plan, recomputed here.
  const continuum::Theorem1 t = continuum::theorem1(f, o.epsilon_m, o.delta_m);
  EXPECT_TRUE(t.feasible);
  const continuum::PlanTrajectory plan(g.config.plan, f);
  const double sigma = plan.min_singular_value().value;
  EXPECT_LE(t.lambda_min, sigma);
  EXPECT_DOUBLE_EQ(g.lambda_min, t.lambda_min);
  EXPECT_NEAR(g.sigma_min, sigma, 1e-9);
  // No two agents closer than the spacing (up to the 0.1 mm rounding), and the
  // leaders' margin keeps containment from limiting more than separation
  // would at the spacing.
  EXPECT_GE(t.D_s, o.spacing_m - 2e-4);
  EXPECT_GE(t.D_b - o.epsilon_m, (o.spacing_m - 2.0 * o.epsilon_m) / 2.0 - 1e-3);
  // The contraction is lambda_min rounded up, so the plan flies at the limit.
  EXPECT_LE(g.plan_scale - g.lambda_min, o.plan == tg::PlanKind::kContract ? 0.0021 : 0.02);
  const auto amp = continuum::local_comm_bound(f);
  EXPECT_NEAR(amp.max_amplification, g.team.max_amplification, 1e-9 * amp.max_amplification);
}

TEST(TeamGenerator, PapersFiveWeightsFromThePapersPositionsAndNeighbours) {
  std::vector<AgentSpec> a = {
      {1, Role::kLeader, Eigen::Vector2d(-2.36, -1.3625), {}},
      {2, Role::kLeader, Eigen::Vector2d(2.36, -1.3625), {}},
      {3, Role::kLeader, Eigen::Vector2d(0.0, 2.7251), {}},
      {4, Role::kFollower, Eigen::Vector2d(-0.8638, -0.4987), {1, 3, 5}},
      {5, Role::kFollower, Eigen::Vector2d(0.8638, -0.4987), {2, 3, 4}},
  };
  const tg::Team t = tg::complete_team(2, a, std::numeric_limits<double>::infinity(), 0.05);
  // Positions are rounded to 0.1 mm, so the weights agree to ~1e-4.
  EXPECT_NEAR(t.weights.at(4).at(1), 0.5, 1e-4);
  EXPECT_NEAR(t.weights.at(4).at(3), 1.0 - std::sqrt(3.0) / 2.0, 1e-4);
  EXPECT_NEAR(t.weights.at(4).at(5), (std::sqrt(3.0) - 1.0) / 2.0, 1e-4);
  EXPECT_NEAR(t.weights.at(5).at(2), 0.5, 1e-4);
  EXPECT_NEAR(t.weights.at(5).at(3), 1.0 - std::sqrt(3.0) / 2.0, 1e-4);
  EXPECT_NEAR(t.weights.at(5).at(4), (std::sqrt(3.0) - 1.0) / 2.0, 1e-4);
  EXPECT_NEAR(t.min_weight, 1.0 - std::sqrt(3.0) / 2.0, 1e-4);
  EXPECT_EQ(t.depth, 1);
  // The cycle 4 <-> 5 amplifies: the same bound continuum-plan reports.
  EXPECT_GT(t.max_amplification, 1.0);

  // Without neighbour lists the generator's own choice is the paper's.
  for (auto& s : a) s.neighbors.clear();
  const tg::Team c = tg::complete_team(2, a, std::numeric_limits<double>::infinity(), 0.05);
  EXPECT_EQ(c.agents[3].neighbors, (std::vector<int>{1, 3, 5}));
  EXPECT_EQ(c.agents[4].neighbors, (std::vector<int>{2, 3, 4}));
}

TEST(TeamGenerator, ChoosesTheNearestAdmissibleSimplex) {
  // A follower at the centre of a unit square grid with a far triangle around.
  std::map<int, Eigen::VectorXd> c = {{1, Eigen::Vector2d(-1, -1)}, {2, Eigen::Vector2d(1, -1)},
                                      {3, Eigen::Vector2d(0, 1)},   {4, Eigen::Vector2d(-9, -9)},
                                      {5, Eigen::Vector2d(9, -9)},  {6, Eigen::Vector2d(0, 9)}};
  const auto nb = tg::choose_in_neighbours(Eigen::Vector2d(0, -0.2), c,
                                           std::numeric_limits<double>::infinity(), 0.05);
  ASSERT_TRUE(nb);
  EXPECT_EQ(*nb, (std::vector<int>{1, 2, 3}));
  // The same with a radius that leaves only two agents: none.
  EXPECT_FALSE(tg::choose_in_neighbours(Eigen::Vector2d(-0.5, -0.9), c, 1.0, 0.05));
  // A minimum weight above what any simplex offers: none.
  EXPECT_FALSE(tg::choose_in_neighbours(Eigen::Vector2d(-0.9, -0.9), c,
                                        std::numeric_limits<double>::infinity(), 0.3));
}

class Planar : public ::testing::TestWithParam<int> {};
TEST_P(Planar, HexTeamIsSoundAndPassesTheorem1) {
  const tg::Generated g = gen(opts(GetParam()));
  expect_sound(g);
}
INSTANTIATE_TEST_SUITE_P(N, Planar, ::testing::Values(3, 4, 5, 12, 40, 100, 200));

class Spatial : public ::testing::TestWithParam<int> {};
TEST_P(Spatial, FccTeamIsSoundPassesTheorem1AndClearsTheGround) {
  const tg::Generated g = gen(opts(GetParam(), 3));
  expect_sound(g);
  const auto low = continuum::lowest_ball(g.config);
  EXPECT_GE(low.height_m, g.options.min_height_m);
  EXPECT_DOUBLE_EQ(g.min_height_m, low.height_m);
  EXPECT_GE(continuum::closest_on_ground(g.config).distance_m,
            2.0 * (g.options.epsilon_m + g.options.delta_m));
}
INSTANTIATE_TEST_SUITE_P(N, Spatial, ::testing::Values(4, 5, 8, 20));

TEST(TeamGenerator, GridAndRandomLayoutsAndBothModes) {
  for (int dim : {2, 3})
    for (auto layout : {tg::Layout::kGrid, tg::Layout::kRandom}) {
      tg::Options o = opts(dim == 2 ? 30 : 10, dim);
      o.layout = layout;
      o.follower_mode = continuum::FollowerMode::kLocal;
      o.spacing_m = 3.0;  // room for the propagated bound
      const tg::Generated g = gen(o);
      expect_sound(g);
      EXPECT_EQ(g.config.team.follower_mode, continuum::FollowerMode::kLocal);
    }
}

TEST(TeamGenerator, RandomLayoutDependsOnTheSeedOnly) {
  tg::Options o = opts(25);
  o.layout = tg::Layout::kRandom;
  o.seed = 7;
  const std::string a = gen(o).yaml, b = gen(o).yaml;
  EXPECT_EQ(a, b);
  o.seed = 8;
  EXPECT_NE(gen(o).yaml, a);
}

TEST(TeamGenerator, RotatePlanTurnsNinetyDegreesAtTheLimit) {
  for (int dim : {2, 3}) {
    tg::Options o = opts(dim == 2 ? 12 : 8, dim);
    o.plan = tg::PlanKind::kRotate;
    const tg::Generated g = gen(o);
    expect_sound(g);
    const continuum::Formation f(g.config);
    const continuum::PlanTrajectory plan(g.config.plan, f);
    const auto a = plan.affine(plan.duration_s());
    // Q = R_z(90 deg) at the end: x -> y, y -> -x, z unchanged.
    EXPECT_NEAR(a.Q(1, 0), 1.0, 1e-3);
    EXPECT_NEAR(a.Q(0, 1), -1.0, 1e-3);
    EXPECT_NEAR(a.Q(0, 0), 0.0, 1e-3);
    if (dim == 3) {
      EXPECT_NEAR(a.Q(2, 2), 1.0, 1e-3);
    }
    // Mid-turn the team is still contracted at (close to) lambda_min.
    EXPECT_LT(g.sigma_min - g.lambda_min, 0.02);
  }
}

TEST(TeamGenerator, CommRadiusIsHonouredOrRefusedNamingTheFollower) {
  const tg::Generated free = gen(opts(40));
  tg::Options o = opts(40);
  o.comm_radius_m = free.team.max_link_m + 0.01;
  const tg::Generated g = gen(o);
  expect_sound(g);
  EXPECT_LE(g.team.max_link_m, o.comm_radius_m);
  o.comm_radius_m = 2.5;  // a hull follower needs a leader farther than that
  try {
    (void)gen(o);
    FAIL() << "a 2.5 m comm radius was accepted";
  } catch (const tg::GenerateError& e) {
    EXPECT_GT(e.agent(), 3);
    const std::string m = e.what();
    EXPECT_NE(m.find("follower " + std::to_string(e.agent())), std::string::npos) << m;
    EXPECT_NE(m.find("need --comm-radius"), std::string::npos) << m;
  }
}

TEST(TeamGenerator, RefusesWithTheReason) {
  const auto refuses = [](tg::Options o, const std::string& what) {
    try {
      (void)gen(o);
      ADD_FAILURE() << "accepted: expected '" << what << "'";
    } catch (const tg::GenerateError& e) {
      EXPECT_NE(std::string(e.what()).find(what), std::string::npos) << e.what();
    }
  };
  refuses(opts(2, 2), "a 2-D team needs at least its 3 leaders");
  refuses(opts(3, 3), "a 3-D team needs at least its 4 leaders");
  refuses(opts(5, 4), "--dimension must be 2 or 3");
  tg::Options o = opts(12);
  o.spacing_m = 0.5;
  refuses(o, "is not more than 2 epsilon");
  o.spacing_m = 1.3;
  refuses(o, "is not more than 2 (epsilon + delta)");
  o = opts(12);
  o.min_weight = 0.4;
  refuses(o, "--min-weight must be in (0, 1/(n+1)]");
  o = opts(12);
  o.comm_radius_m = 0.0;
  refuses(o, "--comm-radius must be > 0");
  o = opts(12);
  o.epsilon_m = -1.0;
  refuses(o, "--epsilon must be > 0");
}

TEST(TeamGenerator, OutputIsDeterministicAndNamesItsCommand) {
  const tg::Options o = opts(12);
  const tg::Generated a = gen(o), b = gen(o);
  EXPECT_EQ(a.yaml, b.yaml);
  EXPECT_NE(a.yaml.find(tg::command_line(o)), std::string::npos);
  EXPECT_NE(a.yaml.find("# w "), std::string::npos);  // weights as comments
}

// Local mode at N = 12, 50, 100, 200 (2-D) and 20 (3-D): layered, acyclic,
// every follower's bound within what Theorem 1 allows at the plan's contraction.
TEST(TeamGenerator, LocalTeamsFitTheirPropagatedBound) {
  for (auto [N, dim] : {std::pair{12, 2}, {50, 2}, {100, 2}, {200, 2}, {20, 3}}) {
    tg::Options o = opts(N, dim);
    o.follower_mode = continuum::FollowerMode::kLocal;
    o.spacing_m = 3.0;
    const tg::Generated g = gen(o);
    SCOPED_TRACE(N);
    expect_sound(g);
    // Unlimited radius: the leaders' own simplex is the best one a follower can
    // have (A = 2) wherever its weights are admissible.
    EXPECT_LE(g.team.max_amplification, 3.0);
  }
}

// A comm radius too small for any layered team is refused (exit 1 in the
// tool) with the smallest radius that fits, and that radius does.
TEST(TeamGenerator, LocalRefusalNamesARadiusThatFits) {
  for (int N : {12, 50}) {
    tg::Options o = opts(N);
    o.follower_mode = continuum::FollowerMode::kLocal;
    o.spacing_m = 3.0;
    o.comm_radius_m = 5.0;
    std::string m;
    try {
      (void)gen(o);
      FAIL() << "a 5 m radius was accepted";
    } catch (const tg::UnfitError& e) {
      m = e.what();
    }
    const std::string key = "would fit with --comm-radius ";
    const auto at = m.find(key);
    ASSERT_NE(at, std::string::npos) << m;
    o.comm_radius_m = std::stod(m.substr(at + key.size()));
    const tg::Generated g = gen(o);
    expect_sound(g);
    EXPECT_LE(g.team.max_link_m, o.comm_radius_m);
    // 2 cm less no longer fits.
    o.comm_radius_m -= 0.02;
    EXPECT_THROW((void)gen(o), tg::UnfitError) << N;
  }
}

// The 50-agent team (spacing 1.5 m, delta 0.4 m): no local topology
// fits, and the refusal says which spacing and which delta would.
TEST(TeamGenerator, LocalRefusalAtTooSmallASpacingSaysWhatFits) {
  tg::Options o = opts(50);
  o.follower_mode = continuum::FollowerMode::kLocal;
  o.spacing_m = 1.5;
  try {
    (void)gen(o);
    FAIL() << "accepted";
  } catch (const tg::UnfitError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("does not fit Theorem 1"), std::string::npos) << m;
    const auto sp = m.find("--spacing ");
    ASSERT_NE(sp, std::string::npos) << m;
    const double spacing = std::stod(m.substr(sp + 10));
    // (2 eps + 4 delta_l) / S <= 1 at least: S >= 2.16 m.
    EXPECT_GE(spacing, 2.16);
    o.spacing_m = spacing;
    expect_sound(gen(o));
    const auto dl = m.find("--delta ");
    ASSERT_NE(dl, std::string::npos) << m;
    o.spacing_m = 1.5;
    o.delta_m = std::stod(m.substr(dl + 8));
    expect_sound(gen(o));
  }
}

TEST(TeamGenerator, LayeredChoiceIsAcyclicAndMinimisesAmplification) {
  // The paper's five positions: both followers see all three leaders inside
  // a 10 m radius, so each listens to the leaders alone (A = 2) rather than to
  // the other follower (the paper's 4 <-> 5 cycle, A = 2.577).
  std::vector<AgentSpec> agents{{1, Role::kLeader, Eigen::Vector2d(-2.36, -1.3625), {}},
                                {2, Role::kLeader, Eigen::Vector2d(2.36, -1.3625), {}},
                                {3, Role::kLeader, Eigen::Vector2d(0.0, 2.7251), {}},
                                {4, Role::kFollower, Eigen::Vector2d(-0.8638, -0.4987), {}},
                                {5, Role::kFollower, Eigen::Vector2d(0.8638, -0.4987), {}}};
  const tg::Layered l = tg::choose_layered_in_neighbours(agents, 10.0, 0.05);
  EXPECT_TRUE(l.unplaced.empty());
  EXPECT_EQ(l.neighbours.at(4), (std::vector<int>{1, 2, 3}));
  EXPECT_NEAR(l.amplification.at(5), 2.0, 1e-12);
  // Follower 5 at the centroid sees every leader within 3 m (2.725 m); follower
  // 4 at (-1, 0.3) does not see leader 2 (3.75 m), so it listens to 1, 3 and 5,
  // placed before it: w = (0.423729, 0.321944, 0.254327), A_4 = 2 + w_5.
  agents[3].position_m = Eigen::Vector2d(-1.0, 0.3);
  agents[4].position_m = Eigen::Vector2d(0.0, 0.0);
  const tg::Layered near = tg::choose_layered_in_neighbours(agents, 3.0, 0.05);
  ASSERT_TRUE(near.unplaced.empty());
  EXPECT_EQ(near.neighbours.at(5), (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(near.neighbours.at(4), (std::vector<int>{1, 3, 5}));
  EXPECT_NEAR(near.amplification.at(4), 2.0 + (1.0 - 1.0 / 2.36 - (0.3 + 1.3625 / 2.36) / 2.7251),
              1e-9);
  // Within 2 m nothing sees all three leaders: nobody can be placed.
  const tg::Layered none = tg::choose_layered_in_neighbours(agents, 2.0, 0.05);
  EXPECT_EQ(none.unplaced, (std::vector<int>{4, 5}));
}

}  // namespace

// A spacing nobody chose is widened to the smallest that fits; one that was
// chosen is refused as before. The widened team names the command that
// writes it again.
TEST(TeamGenerator, LocalDefaultSpacingIsWidenedToTheSmallestThatFits) {
  tg::Options o = opts(50);
  o.follower_mode = continuum::FollowerMode::kLocal;
  EXPECT_THROW(gen(o), tg::UnfitError);  // the default 2 m, chosen
  o.widen_spacing = true;
  const tg::Generated g = gen(o);
  expect_sound(g);
  EXPECT_DOUBLE_EQ(g.requested_spacing_m, 2.0);
  EXPECT_GT(g.options.spacing_m, 2.0);
  EXPECT_LT(g.options.spacing_m, 2.0 * 1.2);
  EXPECT_NE(g.yaml.find(tg::command_line(g.options)), std::string::npos);
  // 0.01 m less does not fit: it is the smallest.
  tg::Options less = g.options;
  less.spacing_m -= 0.01;
  EXPECT_THROW(gen(less), tg::UnfitError);
  // The widened options write the same team again.
  EXPECT_EQ(gen(g.options).yaml, g.yaml);
  // A spacing that fits is kept.
  o.spacing_m = 3.0;
  const tg::Generated kept = gen(o);
  EXPECT_EQ(kept.requested_spacing_m, 0.0);
  EXPECT_EQ(kept.options.spacing_m, 3.0);
}
