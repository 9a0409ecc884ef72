// Obstacles the formation must never touch: convex polygons in 2-D (prisms of
// infinite height at the team's altitude), axis-aligned boxes in 3-D, and the
// clearance between them and a convex set (a simplex, a vehicle's centre).
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

namespace continuum {

/// A convex polytope given by its vertices (rows, k x n, n = 2 or 3), with the
/// outward face normals (2-D: edge normals of the hull; 3-D box: the axes) and
/// the edges the separating-axis test needs.
struct ConvexPolytope {
  Eigen::MatrixXd vertices;
  std::vector<Eigen::VectorXd> normals;  ///< unit, one per face (both signs are tested)
  std::vector<Eigen::VectorXd> edges;    ///< edge directions (3-D only: cross products)
};

struct Obstacle {
  std::string name;
  ConvexPolytope shape;
};

/// The convex hull of 2-D points (Andrew's monotone chain). Throws
/// std::invalid_argument with fewer than three points, points that are not
/// 2-D or finite, or a hull of zero area.
ConvexPolytope convex_polygon(const Eigen::MatrixXd& points);
/// The axis-aligned box [lo, hi] in 2-D or 3-D. Throws std::invalid_argument
/// unless lo < hi in every coordinate.
ConvexPolytope box(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi);
/// A simplex (rows (n+1) x n, n = 2 or 3), e.g. the bounding simplex.
ConvexPolytope simplex_polytope(const Eigen::MatrixXd& vertices);
/// A single point (a vehicle's centre): no faces of its own.
ConvexPolytope point_polytope(const Eigen::VectorXd& p);

/// Signed clearance between two convex polytopes of the same dimension (m):
/// > 0 apart, < 0 overlapping (minus the penetration depth: the shortest
/// translation that separates them), 0 touching. In 2-D it is exact: the
/// separating-axis test over both polygons' edge normals gives the penetration
/// depth, and apart the distance is the smallest edge-to-edge distance. In 3-D
/// the overlap is exact (face normals and edge-edge cross products) and the
/// distance apart is the largest separating-axis gap, a lower bound on the
/// true distance, so a plan judged clear is clear.
double clearance(const ConvexPolytope& a, const ConvexPolytope& b);

/// Distance (m) from point p to the segment a-b, in any dimension (a == b: to
/// the point a).
double distance_to_segment(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                           const Eigen::VectorXd& p);

}  // namespace continuum
