#include "continuum/obstacles.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace continuum {
namespace {

// Projections of a vertex set on a unit axis: [min, max].
std::pair<double, double> project(const Eigen::MatrixXd& V, const Eigen::VectorXd& u) {
  const Eigen::VectorXd p = V * u;
  return {p.minCoeff(), p.maxCoeff()};
}

// Edges of a 2-D polytope whose vertices are in cyclic order (a triangle is
// cyclic in any order); a single point is one degenerate edge.
std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> edges2(const Eigen::MatrixXd& V) {
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> e;
  const Eigen::Index k = V.rows();
  if (k == 1) e.emplace_back(V.row(0).transpose(), V.row(0).transpose());
  for (Eigen::Index i = 0; k > 1 && i < k; ++i)
    e.emplace_back(V.row(i).transpose(), V.row((i + 1) % k).transpose());
  return e;
}

// Outward-or-inward unit normals of the cyclic edges of a 2-D polygon.
std::vector<Eigen::VectorXd> edge_normals2(const Eigen::MatrixXd& V) {
  std::vector<Eigen::VectorXd> n;
  for (const auto& [a, b] : edges2(V)) {
    const Eigen::Vector2d d = b - a;
    if (d.norm() > 0.0) n.push_back(Eigen::Vector2d(-d.y(), d.x()).normalized());
  }
  return n;
}

void check_points(const Eigen::MatrixXd& P, const char* what) {
  if (P.cols() != 2 && P.cols() != 3)
    throw std::invalid_argument(std::string(what) + ": points must be 2-D or 3-D");
  if (!P.allFinite()) throw std::invalid_argument(std::string(what) + ": points must be finite");
}

}  // namespace

double distance_to_segment(const Eigen::VectorXd& a, const Eigen::VectorXd& b,
                           const Eigen::VectorXd& p) {
  const Eigen::VectorXd ab = b - a;
  const double len2 = ab.squaredNorm();
  const double s = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + s * ab - p).norm();
}

ConvexPolytope convex_polygon(const Eigen::MatrixXd& points) {
  check_points(points, "convex_polygon");
  if (points.cols() != 2) throw std::invalid_argument("convex_polygon: points must be 2-D");
  if (points.rows() < 3) throw std::invalid_argument("convex_polygon: needs at least 3 points");
  std::vector<Eigen::Vector2d> p;
  for (Eigen::Index i = 0; i < points.rows(); ++i) p.push_back(points.row(i).transpose());
  std::sort(p.begin(), p.end(), [](const auto& a, const auto& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  const auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a,
                        const Eigen::Vector2d& b) {
    return (a.x() - o.x()) * (b.y() - o.y()) - (a.y() - o.y()) * (b.x() - o.x());
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0.0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i]) <= 0.0) --k;
    h[k++] = p[i];
  }
  h.resize(k - 1);
  double area = 0.0;
  for (std::size_t i = 0; i < h.size(); ++i) {
    const auto& a = h[i];
    const auto& b = h[(i + 1) % h.size()];
    area += a.x() * b.y() - a.y() * b.x();
  }
  if (h.size() < 3 || !(std::abs(area) > 1e-12))
    throw std::invalid_argument("convex_polygon: the points span no area");
  ConvexPolytope c;
  c.vertices.resize(static_cast<Eigen::Index>(h.size()), 2);
  for (std::size_t i = 0; i < h.size(); ++i)
    c.vertices.row(static_cast<Eigen::Index>(i)) = h[i].transpose();
  c.normals = edge_normals2(c.vertices);
  return c;
}

ConvexPolytope box(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
  const Eigen::Index n = lo.size();
  if ((n != 2 && n != 3) || hi.size() != n)
    throw std::invalid_argument("box: corners must both be 2-D or 3-D");
  if (!lo.allFinite() || !hi.allFinite() || !((hi - lo).array() > 0.0).all())
    throw std::invalid_argument("box: needs finite corners with min < max in every coordinate");
  ConvexPolytope c;
  if (n == 2) {
    c.vertices.resize(4, 2);
    c.vertices << lo.x(), lo.y(), hi.x(), lo.y(), hi.x(), hi.y(), lo.x(), hi.y();
    c.normals = edge_normals2(c.vertices);
    return c;
  }
  c.vertices.resize(8, 3);
  for (int i = 0; i < 8; ++i)
    c.vertices.row(i) << ((i & 1) ? hi : lo)(0), ((i & 2) ? hi : lo)(1), ((i & 4) ? hi : lo)(2);
  for (int k = 0; k < 3; ++k) {
    c.normals.push_back(Eigen::Vector3d::Unit(k));
    c.edges.push_back(Eigen::Vector3d::Unit(k));
  }
  return c;
}

ConvexPolytope simplex_polytope(const Eigen::MatrixXd& V) {
  check_points(V, "simplex_polytope");
  if (V.rows() != V.cols() + 1)
    throw std::invalid_argument("simplex_polytope: needs n+1 vertices in n-D");
  ConvexPolytope c;
  c.vertices = V;
  if (V.cols() == 2) {
    c.normals = edge_normals2(V);
    return c;
  }
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const Eigen::Vector3d e = (V.row(j) - V.row(i)).transpose();
      c.edges.push_back(e);
      for (int k = j + 1; k < 4; ++k) {
        const Eigen::Vector3d nrm = e.cross(Eigen::Vector3d((V.row(k) - V.row(i)).transpose()));
        if (nrm.norm() > 0.0) c.normals.push_back(nrm.normalized());
      }
    }
  return c;
}

ConvexPolytope point_polytope(const Eigen::VectorXd& p) {
  if (p.size() != 2 && p.size() != 3) throw std::invalid_argument("point_polytope: 2-D or 3-D");
  ConvexPolytope c;
  c.vertices = p.transpose();
  return c;
}

double clearance(const ConvexPolytope& a, const ConvexPolytope& b) {
  const Eigen::Index n = a.vertices.cols();
  if (b.vertices.cols() != n || a.vertices.rows() == 0 || b.vertices.rows() == 0)
    throw std::invalid_argument("clearance: polytopes of different dimensions");
  std::vector<Eigen::VectorXd> axes = a.normals;
  axes.insert(axes.end(), b.normals.begin(), b.normals.end());
  if (n == 3)
    for (const auto& ea : a.edges)
      for (const auto& eb : b.edges) {
        const Eigen::Vector3d c = Eigen::Vector3d(ea).cross(Eigen::Vector3d(eb));
        if (c.norm() > 1e-12 * ea.norm() * eb.norm()) axes.push_back(c.normalized());
      }
  double sat = -std::numeric_limits<double>::infinity();
  for (const auto& u : axes) {
    const auto [amin, amax] = project(a.vertices, u);
    const auto [bmin, bmax] = project(b.vertices, u);
    sat = std::max(sat, std::max(bmin - amax, amin - bmax));
  }
  if (n == 3 || sat < 0.0) return sat;
  // Apart in 2-D: the closest points lie on the boundaries.
  double best = std::numeric_limits<double>::infinity();
  const auto ea = edges2(a.vertices), eb = edges2(b.vertices);
  for (const auto& [p0, p1] : ea)
    for (const auto& [q0, q1] : eb)
      best = std::min({best, distance_to_segment(q0, q1, p0), distance_to_segment(q0, q1, p1),
                       distance_to_segment(p0, p1, q0), distance_to_segment(p0, p1, q1)});
  return best;
}

}  // namespace continuum
