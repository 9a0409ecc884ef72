// Theorem 1 in 3-D against hand-computed cases (docs/theory.md "Theorem 1 in
// 3-D"): a regular tetrahedron on alternate corners of a cube of side 2s
// (edge 2 sqrt(2) s) with a follower at its centroid, s = 2 m.
//   inradius r_in = s / sqrt(3) = 1.154701 m          (= D_b)
//   centroid-to-vertex sqrt(3) s = 3.464102 m  < edge (= D_s)
//   delta_max = min{(D_s - 2 eps)/2, D_b - eps} = D_b - eps = 0.874701 m
//   lambda_min = (delta + eps) / (delta_max + eps) = 0.68 / 1.154701 = 0.588897
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "continuum/config.hpp"
#include "continuum/formation.hpp"
#include "continuum/safety.hpp"
#include "continuum/team.hpp"
#include "continuum/trajectory.hpp"

namespace {

using continuum::load_team_config;
const std::string kDir = std::string(CONTINUUM_SOURCE_DIR) + "/tests/config/three_d/";

TEST(Theorem1In3D, RegularTetrahedronByHand) {
  const auto cfg = load_team_config(kDir + "regular_tetrahedron.yaml");
  const continuum::Formation f(cfg);
  for (const auto& [j, w] : f.weights().at(5)) EXPECT_NEAR(w, 0.25, 1e-12) << j;
  const auto t = continuum::theorem1(f, 0.28, 0.40);
  const double s = 2.0, r_in = s / std::sqrt(3.0);
  EXPECT_NEAR(t.D_b, r_in, 1e-9);
  EXPECT_NEAR(t.D_s, std::sqrt(3.0) * s, 1e-9);
  EXPECT_NEAR(t.D_l, 0.68, 1e-12);
  EXPECT_NEAR(t.delta_max, r_in - 0.28, 1e-9);
  EXPECT_NEAR(t.lambda_min, 0.68 / r_in, 1e-9);
  EXPECT_TRUE(t.feasible);
  // The bounding tetrahedron: every face moved out by D_l, i.e. the dilation
  // about the incenter (here the centroid) by (r_in + D_l) / r_in.
  const Eigen::MatrixXd P0 = f.leading_simplex_reference();
  const Eigen::MatrixXd B = continuum::bounding_simplex(P0, t.D_l);
  const Eigen::RowVectorXd c = P0.colwise().mean();
  EXPECT_LT(((B.rowwise() - c) - (P0.rowwise() - c) * ((r_in + 0.68) / r_in)).norm(), 1e-9);
  const Eigen::VectorXd centre = c.transpose();
  EXPECT_NEAR(continuum::signed_distance_to_simplex(B, centre), r_in + 0.68, 1e-9);
  // A point just inside one face of the leading tetrahedron: D_b of that point.
  const Eigen::Vector3d face_centre = (P0.row(0) + P0.row(1) + P0.row(2)).transpose() / 3.0;
  const Eigen::Vector3d inward = (centre - face_centre).normalized();
  EXPECT_NEAR(continuum::signed_distance_to_simplex(P0, face_centre + 0.1 * inward), 0.1, 1e-9);
  EXPECT_NEAR(continuum::signed_distance_to_simplex(P0, face_centre - 0.1 * inward), -0.1, 1e-9);
  // The plan contracts to 0.6 and tilts by 10 degrees: sigma_min(Q) = 0.6
  // at the waypoints; the chord to the tilted pose dips it by cos(5 deg) at most.
  const continuum::PlanTrajectory plan(cfg.plan, f);
  const auto ms = plan.min_singular_value();
  EXPECT_LE(ms.value, 0.6 + 1e-9);
  EXPECT_GE(ms.value, 0.6 * std::cos(5.0 * std::numbers::pi / 180.0) - 1e-9);
  EXPECT_GE(ms.value, t.lambda_min);
  // Lowest ball: a bottom leader (z = 2) at scale 1, 2 - 0.68 = 1.32 m.
  const auto low = continuum::lowest_ball(cfg);
  EXPECT_NEAR(low.height_m, 1.32, 1e-9);
  EXPECT_EQ(low.waypoint, 0);
  // Standing under their start positions the closest pair is a leader and
  // the follower, 2 sqrt(2) m apart.
  EXPECT_NEAR(continuum::closest_on_ground(cfg).distance_m, 2.0 * std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(continuum::max_start_height_m(cfg), 6.0, 1e-12);
  EXPECT_NEAR(continuum::start_heights(cfg).at(5), 4.0, 1e-12);
}

TEST(Theorem1In3D, A170DegreeTurnInOneSegmentViolatesItMidSegment) {
  const auto cfg = load_team_config(kDir + "rotate170.yaml");
  const continuum::Formation f(cfg);
  const auto t = continuum::theorem1(f, 0.28, 0.40);
  const continuum::PlanTrajectory plan(cfg.plan, f);
  const auto ms = plan.min_singular_value();
  // Q(T/2) = (I + R_z(170))/2: the xy block has singular values cos(85 deg).
  EXPECT_NEAR(ms.value, std::cos(85.0 * std::numbers::pi / 180.0), 1e-6);
  EXPECT_NEAR(ms.time_s, 3.75 / 2.0, 1e-4);
  EXPECT_LT(ms.value, t.lambda_min);
  // Both ends are rigid motions: sigma_min 1.
  EXPECT_NEAR(continuum::singular_values(plan.affine(0.0).Q).minCoeff(), 1.0, 1e-12);
  EXPECT_NEAR(continuum::singular_values(plan.affine(3.75).Q).minCoeff(), 1.0, 1e-12);
}

TEST(Theorem1In3D, FlatTetrahedronIsRefused) {
  EXPECT_THROW((void)load_team_config(std::string(CONTINUUM_SOURCE_DIR) +
                                      "/tests/config/bad/dimension3_flat_leaders.yaml"),
               continuum::yaml::ConfigError);
  Eigen::MatrixXd flat(4, 3);
  flat << 0, 0, 1, 4, 0, 1, 0, 4, 1, 4, 4, 1;
  EXPECT_THROW((void)continuum::bounding_simplex(flat, 0.5), std::invalid_argument);
  EXPECT_THROW((void)continuum::affine_from_leaders(flat, flat), std::invalid_argument);
}

}  // namespace
