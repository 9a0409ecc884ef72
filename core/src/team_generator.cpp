#include "continuum/team_generator.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>
#include <set>
#include <sstream>
#include <tuple>

#include "continuum/formation.hpp"
#include "continuum/local_comm.hpp"
#include "continuum/safety.hpp"
#include "continuum/team.hpp"
#include "continuum/trajectory.hpp"

namespace continuum::teamgen {
namespace {

// Positions are written with 0.1 mm resolution and every check runs on the
// rounded values, so the file is exactly what was checked.
constexpr double kRound_m = 1e-4;
// The leading simplex clears every follower by this many spacings, so that
// D_b - eps >= (D_s - 2 eps) / 2: separation, not containment, sets lambda_min.
constexpr double kLeaderMarginSpacings = 1.0;
// The paper's square: 1 m sides for a 4.72 m leading edge.
constexpr double kPaperEdge_m = 4.72;
constexpr double kPaperSquare_m = 1.0;
// The paper's segments: 1 m in 3.75 s, a 0.5 m/s peak; no segment is shorter.
constexpr double kPaperSegment_s = 3.75;
constexpr double kPeakSpeed_m_s = 0.5;
// The rotate plan turns in steps of this many degrees: a straight-line blend
// of two rotations by a apart dips sigma_min to cos(a/2) mid-segment.
constexpr int kRotateSteps = 6;
constexpr double kRotate_deg = 90.0;
// 3-D: the lowest ball clears min_height + delta by at least this (m).
constexpr double kHeightClearance_m = 0.3;

double round_to(double v, double q) { return std::round(v / q) * q; }
double ceil_to(double v, double q) { return std::ceil(v / q - 1e-9) * q; }

std::string num(double v, int decimals = 4) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  std::string s = buf;
  if (s == "-0.0000" || s == "-0.000" || s == "-0.00") s.erase(0, 1);
  return s;
}

std::string vec(const Eigen::VectorXd& v, int decimals = 4) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + num(v(i), decimals);
  return s + "]";
}

std::string ids(const std::vector<int>& v) {
  std::string s;
  for (int id : v) s += (s.empty() ? "" : ", ") + std::to_string(id);
  return s;
}

// Vertices of the template simplex (centroid 0): the paper's triangle order in
// 2-D (bottom left, bottom right, top); in 3-D a regular tetrahedron on
// alternate corners of a cube, two vertices low and two high, whose
// projections onto the ground form a square: no vertex stands above the
// centroid, where the followers are.
Eigen::MatrixXd template_vertices(int n) {
  Eigen::MatrixXd V(n + 1, n);
  if (n == 2)
    V << -std::sqrt(3.0) / 2.0, -0.5, std::sqrt(3.0) / 2.0, -0.5, 0.0, 1.0;
  else
    V << 1, -1, -1, -1, 1, -1, 1, 1, 1, -1, -1, 1;
  if (n == 3) V /= std::sqrt(3.0);
  return V;
}

// Outward unit normal of the facet opposite each vertex of the template.
Eigen::MatrixXd facet_normals(int n) {
  const Eigen::MatrixXd V = template_vertices(n);
  Eigen::MatrixXd U(n + 1, n);
  for (int k = 0; k <= n; ++k) U.row(k) = -V.row(k).normalized();
  return U;
}

// The simplex {x : u_k . x <= h_k}: a translated, scaled copy of the template.
Eigen::MatrixXd simplex_from_offsets(const Eigen::MatrixXd& U, const Eigen::VectorXd& h) {
  const Eigen::Index n = U.cols();
  Eigen::MatrixXd V(n + 1, n);
  for (Eigen::Index k = 0; k <= n; ++k) {
    Eigen::MatrixXd A(n, n);
    Eigen::VectorXd b(n);
    for (Eigen::Index j = 0, r = 0; j <= n; ++j)
      if (j != k) A.row(r) = U.row(j), b(r++) = h(j);
    V.row(k) = A.fullPivLu().solve(b).transpose();
  }
  return V;
}

double horizontal(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return (a.head<2>() - b.head<2>()).norm();
}

// Uniform double in [0, 1) from the top 53 bits: the same on every platform,
// unlike std::uniform_real_distribution.
double unit(std::mt19937_64& g) { return static_cast<double>(g() >> 11) * 0x1.0p-53; }

// Candidate follower positions around the origin, at least `spacing` apart.
std::vector<Eigen::VectorXd> candidates(const Options& o, int reach) {
  const int n = o.dimension;
  const double S = o.spacing_m;
  std::vector<Eigen::VectorXd> out;
  if (o.layout == Layout::kRandom) {
    std::mt19937_64 g(o.seed);
    const double half = reach * S;
    const int tries = 60 * static_cast<int>(std::pow(2 * reach + 1, n));
    for (int t = 0; t < tries; ++t) {
      Eigen::VectorXd p(n);
      for (int d = 0; d < n; ++d) p(d) = round_to((2.0 * unit(g) - 1.0) * half, kRound_m);
      bool ok = true;
      for (const auto& q : out)
        if ((p - q).norm() < S) {
          ok = false;
          break;
        }
      if (ok) out.push_back(p);
    }
    return out;
  }
  const bool hex = o.layout == Layout::kHex;
  for (int i = -reach; i <= reach; ++i)
    for (int j = -reach; j <= reach; ++j)
      for (int k = (n == 3 ? -reach : 0); k <= (n == 3 ? reach : 0); ++k) {
        Eigen::VectorXd p(n);
        if (n == 2) {
          if (hex)
            p << S * (i + 0.5 * j), S * std::sqrt(3.0) / 2.0 * j;
          else
            p << S * i, S * j;
        } else if (hex) {
          // Face-centred cubic: nearest neighbours S apart.
          if ((i + j + k) % 2 != 0) continue;
          p << i, j, k;
          p *= S / std::sqrt(2.0);
        } else {
          p << S * i, S * j, S * k;
        }
        out.push_back(p);
      }
  if (n == 3) {
    // A generic orientation, so that few lattice points stand above one
    // another: the vehicles take off vertically from under their positions.
    const double a = 0.35, b = 0.6;
    Eigen::Matrix3d Rz, Rx;
    Rz << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
    Rx << 1, 0, 0, 0, std::cos(b), -std::sin(b), 0, std::sin(b), std::cos(b);
    for (auto& p : out) p = Rz * Rx * p;
  }
  for (auto& p : out)
    for (Eigen::Index d = 0; d < p.size(); ++d) p(d) = round_to(p(d), kRound_m);
  return out;
}

struct Layout0 {
  Eigen::MatrixXd leaders;  // (n+1) x n
  std::vector<Eigen::VectorXd> followers;
};

// Leaders: the template simplex pushed out until it clears every follower by
// the margin; its vertices are then rounded, and the clearance re-checked.
Eigen::MatrixXd leading_simplex(const Eigen::MatrixXd& U, const std::vector<Eigen::VectorXd>& F,
                                double margin) {
  const Eigen::Index n = U.cols();
  Eigen::VectorXd h = Eigen::VectorXd::Constant(n + 1, -std::numeric_limits<double>::infinity());
  for (const auto& p : F)
    for (Eigen::Index k = 0; k <= n; ++k) h(k) = std::max(h(k), U.row(k).dot(p));
  h.array() += margin;
  Eigen::MatrixXd V = simplex_from_offsets(U, h);
  return V.unaryExpr([](double v) { return round_to(v, kRound_m); });
}

// Chooses M followers among the candidates in order of the simplex gauge (so
// the team fills a copy of the leading simplex), and the leaders around them.
// In 3-D every vehicle also keeps `ground_sep` from every other horizontally.
Layout0 choose_layout(const Options& o, double ground_sep) {
  const int n = o.dimension;
  const int M = o.agents - (n + 1);
  const Eigen::MatrixXd U = facet_normals(n);
  const double margin = kLeaderMarginSpacings * o.spacing_m;
  for (int reach = 2;; reach += 2) {
    std::vector<Eigen::VectorXd> c = candidates(o, reach);
    const int max_reach = n == 2 ? 64 : 16;
    if (static_cast<int>(c.size()) < M && reach < max_reach) continue;
    const auto key = [&](const Eigen::VectorXd& p) {
      double g = -std::numeric_limits<double>::infinity();
      for (int k = 0; k <= n; ++k) g = std::max(g, U.row(k).dot(p));
      return std::make_tuple(std::llround(g * 1e6), std::llround(p.squaredNorm() * 1e6),
                             std::llround(p(0) * 1e4), std::llround(p(1) * 1e4),
                             n == 3 ? std::llround(p(2) * 1e4) : 0LL);
    };
    std::vector<std::pair<decltype(key(c[0])), std::size_t>> order;
    for (std::size_t i = 0; i < c.size(); ++i) order.emplace_back(key(c[i]), i);
    std::sort(order.begin(), order.end());
    std::vector<bool> excluded(c.size(), false);
    for (int round = 0; round < 1000; ++round) {
      Layout0 L;
      for (const auto& [k, i] : order) {
        if (static_cast<int>(L.followers.size()) == M) break;
        if (excluded[i]) continue;
        bool ok = true;
        if (n == 3)
          for (const auto& q : L.followers)
            if (horizontal(c[i], q) < ground_sep) {
              ok = false;
              break;
            }
        if (ok) L.followers.push_back(c[i]);
      }
      if (static_cast<int>(L.followers.size()) < M) break;  // widen the candidate region
      if (M == 0) {
        // No follower: the leaders alone, a template scaled to the spacing.
        L.leaders = (template_vertices(n) * (o.spacing_m / std::sqrt(2.0 * (1.0 + 1.0 / n))))
                        .unaryExpr([](double v) { return round_to(v, kRound_m); });
        return L;
      }
      L.leaders = leading_simplex(U, L.followers, margin);
      // A follower that stands (horizontally, in 3-D) too near a leader is
      // dropped and the next candidate taken.
      bool clash = false;
      for (const auto& entry : order) {
        // A plain name, not a structured binding: clang 14 (the fuzz build)
        // cannot capture a binding in the lambda below.
        const auto i = entry.second;
        if (excluded[i]) continue;
        if (std::find_if(L.followers.begin(), L.followers.end(),
                         [&](const Eigen::VectorXd& f) { return f == c[i]; }) == L.followers.end())
          continue;
        for (Eigen::Index l = 0; l <= n; ++l) {
          const Eigen::VectorXd v = L.leaders.row(l).transpose();
          if ((v - c[i]).norm() < o.spacing_m || (n == 3 && horizontal(v, c[i]) < ground_sep)) {
            excluded[i] = clash = true;
            break;
          }
        }
      }
      if (!clash) return L;
    }
    if (reach >= max_reach)
      throw GenerateError("cannot place " + std::to_string(M) + " followers " +
                          num(o.spacing_m, 3) + " m apart (layout exhausted)");
  }
}

bool nearly_degenerate(const Eigen::MatrixXd& N) {
  const Eigen::Index n = N.cols();
  Eigen::MatrixXd E = (N.bottomRows(n).rowwise() - N.row(0)).transpose();
  const double scale = E.colwise().norm().maxCoeff();
  return !(scale > 0.0) ||
         std::abs(E.determinant()) < 1e-9 * std::pow(scale, static_cast<double>(n));
}

}  // namespace

std::optional<std::vector<int>> choose_in_neighbours(
    const Eigen::VectorXd& position, const std::map<int, Eigen::VectorXd>& candidates,
    double comm_radius_m, double min_weight, const std::set<int>& always) {
  const auto n = position.size();
  std::vector<std::pair<double, int>> near;
  for (const auto& [id, p] : candidates) {
    const double d = (p - position).norm();
    if (d <= comm_radius_m) near.emplace_back(d, id);
  }
  std::sort(near.begin(), near.end());
  if (static_cast<Eigen::Index>(near.size()) < n + 1) return std::nullopt;
  // The `always` agents (the leaders) go to the front of the search beyond the
  // nearest few, in distance order; the order among the rest is unchanged.
  std::stable_partition(
      near.begin() + std::min<std::ptrdiff_t>(3 * n + 4, static_cast<std::ptrdiff_t>(near.size())),
      near.end(), [&](const auto& e) { return always.count(e.second) != 0; });
  // The nearest few suffice for an interior follower; a follower on the
  // team's hull needs a leader, so the widest search takes every candidate.
  for (std::size_t K :
       {static_cast<std::size_t>(3 * n + 4), static_cast<std::size_t>(6 * n + 8), near.size()}) {
    K = std::min(K, near.size());
    if (K > 40) K = 40;  // C(40, 4) = 91390 simplices: the most worth trying
    bool found = false;
    std::tuple<double, double, std::vector<int>> best;
    std::vector<int> pick(static_cast<std::size_t>(n + 1));
    // Enumerate (n+1)-subsets of near[0..K) in lexicographic order.
    std::vector<std::size_t> idx(static_cast<std::size_t>(n + 1));
    for (std::size_t i = 0; i < idx.size(); ++i) idx[i] = i;
    while (idx.size() <= K) {
      Eigen::MatrixXd N(n + 1, n);
      double far = 0.0;
      for (std::size_t j = 0; j < idx.size(); ++j) {
        N.row(static_cast<Eigen::Index>(j)) = candidates.at(near[idx[j]].second).transpose();
        far = std::max(far, near[idx[j]].first);
      }
      if (!nearly_degenerate(N) && (!found || far <= std::get<0>(best))) {
        Eigen::VectorXd w;
        try {
          w = barycentric_weights(N, position);
        } catch (const std::invalid_argument&) {
          w = Eigen::VectorXd::Constant(n + 1, -1.0);  // degenerate by core's own test
        }
        const double wmin = w.minCoeff();
        if (wmin >= min_weight) {
          for (std::size_t j = 0; j < idx.size(); ++j) pick[j] = near[idx[j]].second;
          std::sort(pick.begin(), pick.end());
          auto cand = std::make_tuple(far, -wmin, pick);
          if (!found || cand < best) best = cand, found = true;
        }
      }
      // Next combination.
      std::size_t i = idx.size();
      while (i > 0 && idx[i - 1] == K - idx.size() + i - 1) --i;
      if (i == 0) break;
      ++idx[i - 1];
      for (std::size_t j = i; j < idx.size(); ++j) idx[j] = idx[j - 1] + 1;
    }
    if (found) return std::get<2>(best);
    if (K == near.size() || K == 40) break;
  }
  return std::nullopt;
}

Layered choose_layered_in_neighbours(const std::vector<AgentSpec>& agents, double comm_radius_m,
                                     double min_weight) {
  Layered out;
  if (agents.empty()) return out;
  const Eigen::Index n = agents.front().position_m.size();
  std::map<int, Eigen::VectorXd> pos;
  std::vector<int> leaders, placed;
  std::set<int> open;
  for (const auto& a : agents) {
    pos[a.id] = a.position_m;
    if (a.role == Role::kLeader) {
      leaders.push_back(a.id);
      placed.push_back(a.id);
      out.amplification[a.id] = 1.0;
    } else {
      open.insert(a.id);
    }
  }
  struct Best {
    double score = std::numeric_limits<double>::infinity();
    double far = std::numeric_limits<double>::infinity();
    std::vector<int> ids;
  };
  std::map<int, Best> best;
  const auto consider = [&](int u, std::vector<int> simplex) {
    Eigen::MatrixXd A(n + 1, n + 1), N(n + 1, n);
    double far = 0.0;
    for (Eigen::Index k = 0; k <= n; ++k) {
      const Eigen::VectorXd& p = pos.at(simplex[static_cast<std::size_t>(k)]);
      far = std::max(far, (p - pos.at(u)).norm());
      N.row(k) = p.transpose();
      A.col(k) << p, 1.0;
    }
    if (far > comm_radius_m || nearly_degenerate(N)) return;
    Eigen::VectorXd b(n + 1);
    b << pos.at(u), 1.0;
    const Eigen::VectorXd w = A.partialPivLu().solve(b);
    if (!(w.minCoeff() >= min_weight)) return;
    double score = 1.0;
    for (Eigen::Index k = 0; k <= n; ++k)
      score += w(k) * out.amplification.at(simplex[static_cast<std::size_t>(k)]);
    std::sort(simplex.begin(), simplex.end());
    Best& cur = best[u];
    if (std::tie(score, far, simplex) < std::tie(cur.score, cur.far, cur.ids))
      cur = {score, far, simplex};
  };
  // The follower's nearest placed agents within the radius (the leaders
  // always among them), then every simplex of them that contains `newest`.
  const auto update = [&](int u, int newest) {
    std::vector<std::pair<double, int>> near;
    for (int q : placed) {
      if (q == newest) continue;
      const double d = (pos.at(q) - pos.at(u)).norm();
      if (d <= comm_radius_m) near.emplace_back(d, q);
    }
    std::sort(near.begin(), near.end());
    std::vector<int> pool;
    const std::size_t K = static_cast<std::size_t>(3 * n + 3);
    for (std::size_t i = 0; i < near.size(); ++i)
      if (i < K || std::find(leaders.begin(), leaders.end(), near[i].second) != leaders.end())
        pool.push_back(near[i].second);
    const std::size_t k = static_cast<std::size_t>(newest == 0 ? n + 1 : n);
    if (pool.size() < k) return;
    std::vector<std::size_t> idx(k);
    for (std::size_t i = 0; i < k; ++i) idx[i] = i;
    while (true) {
      std::vector<int> simplex;
      for (std::size_t i : idx) simplex.push_back(pool[i]);
      if (newest != 0) simplex.push_back(newest);
      consider(u, simplex);
      std::size_t i = k;
      while (i > 0 && idx[i - 1] == pool.size() - k + i - 1) --i;
      if (i == 0) break;
      ++idx[i - 1];
      for (std::size_t j = i; j < k; ++j) idx[j] = idx[j - 1] + 1;
    }
  };
  for (int u : open) update(u, 0);
  while (!open.empty()) {
    int next = 0;
    for (int u : open) {
      const auto it = best.find(u);
      if (it == best.end() || !std::isfinite(it->second.score)) continue;
      if (next == 0 || it->second.score < best.at(next).score) next = u;
    }
    if (next == 0) break;
    out.neighbours[next] = best.at(next).ids;
    out.amplification[next] = best.at(next).score;
    out.order.push_back(next);
    placed.push_back(next);
    open.erase(next);
    for (int u : open) {
      // No simplex scores below 1 + the smallest amplification, i.e. 2.
      const auto it = best.find(u);
      if (it != best.end() && it->second.score <= 2.0 + 1e-12) continue;
      if ((pos.at(u) - pos.at(next)).norm() <= comm_radius_m) update(u, next);
    }
  }
  out.unplaced.assign(open.begin(), open.end());
  return out;
}

Team complete_team(int dimension, std::vector<AgentSpec> agents, double comm_radius_m,
                   double min_weight) {
  Team t;
  t.dimension = dimension;
  std::map<int, Eigen::VectorXd> pos;
  std::set<int> leaders;
  for (const auto& a : agents) {
    pos[a.id] = a.position_m;
    if (a.role == Role::kLeader) leaders.insert(a.id);
  }
  for (auto& a : agents) {
    if (a.role != Role::kFollower || !a.neighbors.empty()) continue;
    std::map<int, Eigen::VectorXd> others = pos;
    others.erase(a.id);
    auto nb = choose_in_neighbours(a.position_m, others, comm_radius_m, min_weight, leaders);
    if (!nb) {
      std::string need;
      if (std::isfinite(comm_radius_m))
        if (auto any =
                choose_in_neighbours(a.position_m, others, std::numeric_limits<double>::infinity(),
                                     min_weight, leaders)) {
          double far = 0.0;
          for (int j : *any) far = std::max(far, (pos[j] - a.position_m).norm());
          need = "; the nearest admissible in-neighbours (" + ids(*any) + ") need --comm-radius " +
                 num(ceil_to(far, 0.01), 2) + " m";
        }
      throw GenerateError(
          "follower " + std::to_string(a.id) + " at " + vec(a.position_m) + " has no " +
              std::to_string(dimension + 1) + " in-neighbours within the comm radius " +
              (std::isfinite(comm_radius_m) ? num(comm_radius_m, 2) + " m"
                                            : std::string("(unlimited)")) +
              " whose simplex contains it with every weight >= " + num(min_weight, 3) + need,
          a.id);
    }
    a.neighbors = *nb;
  }
  t.min_weight = std::numeric_limits<double>::infinity();
  for (const auto& a : agents) {
    if (a.role != Role::kFollower) continue;
    Eigen::MatrixXd N(dimension + 1, dimension);
    for (int k = 0; k <= dimension; ++k) {
      const int j = a.neighbors.at(static_cast<std::size_t>(k));
      const double d = (pos.at(j) - a.position_m).norm();
      if (d > comm_radius_m)
        throw GenerateError("follower " + std::to_string(a.id) + ": in-neighbour " +
                                std::to_string(j) + " is " + num(d, 3) +
                                " m away, beyond the comm radius " + num(comm_radius_m, 3) + " m",
                            a.id);
      t.max_link_m = std::max(t.max_link_m, d);
      N.row(k) = pos.at(j).transpose();
    }
    Eigen::VectorXd w;
    try {
      w = barycentric_weights(N, a.position_m);
    } catch (const std::invalid_argument&) {
      throw GenerateError("follower " + std::to_string(a.id) + ": in-neighbours " +
                              ids(a.neighbors) + " span no simplex (degenerate)",
                          a.id);
    }
    for (int k = 0; k <= dimension; ++k) {
      if (w(k) < min_weight)
        throw GenerateError("follower " + std::to_string(a.id) + ": weight on in-neighbour " +
                                std::to_string(a.neighbors[static_cast<std::size_t>(k)]) + " is " +
                                num(w(k), 4) + " < the minimum weight " + num(min_weight, 4),
                            a.id);
      t.weights[a.id][a.neighbors[static_cast<std::size_t>(k)]] = w(k);
      t.min_weight = std::min(t.min_weight, w(k));
    }
  }
  // Reachability: the shortest chain of in-neighbours from each follower to a leader.
  std::map<int, int> depth;
  for (int l : leaders) depth[l] = 0;
  for (bool grew = true; grew;) {
    grew = false;
    for (const auto& a : agents) {
      if (a.role != Role::kFollower) continue;
      for (int j : a.neighbors)
        if (depth.count(j) && (!depth.count(a.id) || depth[j] + 1 < depth[a.id])) {
          depth[a.id] = depth[j] + 1;
          grew = true;
        }
    }
  }
  for (const auto& a : agents) {
    if (a.role != Role::kFollower) continue;
    if (!depth.count(a.id))
      throw GenerateError("follower " + std::to_string(a.id) +
                              " is not reached from the leaders through the in-neighbour graph",
                          a.id);
    t.depth = std::max(t.depth, depth[a.id]);
  }
  try {
    const Formation f(dimension, agents);
    const LocalCommBound b = local_comm_bound(f);
    t.amplification = b.amplification;
    t.max_amplification = b.max_amplification;
  } catch (const std::invalid_argument& e) {
    throw GenerateError(e.what());
  }
  if (t.weights.empty()) t.min_weight = 0.0;
  t.agents = std::move(agents);
  return t;
}

std::string command_line(const Options& o) {
  std::ostringstream s;
  s << "continuum-team generate --agents " << o.agents << " --dimension " << o.dimension
    << " --layout "
    << (o.layout == Layout::kHex    ? "hex"
        : o.layout == Layout::kGrid ? "grid"
                                    : "random");
  if (o.layout == Layout::kRandom) s << " --seed " << o.seed;
  s << " --spacing " << num(o.spacing_m, 3) << " --epsilon " << num(o.epsilon_m, 3) << " --delta "
    << num(o.delta_m, 3) << " --follower-mode "
    << (o.follower_mode == FollowerMode::kLocal ? "local" : "global");
  if (std::isfinite(o.comm_radius_m)) s << " --comm-radius " << num(o.comm_radius_m, 3);
  s << " --min-weight " << num(o.min_weight, 3) << " --plan "
    << (o.plan == PlanKind::kContract ? "contract" : "rotate");
  if (o.dimension == 2)
    s << " --altitude " << num(o.altitude_m, 3);
  else
    s << " --min-height " << num(o.min_height_m, 3);
  return s.str();
}

namespace {

void validate(const Options& o) {
  const int n = o.dimension;
  if (n != 2 && n != 3)
    throw GenerateError("--dimension must be 2 or 3, found " + std::to_string(n));
  if (o.agents < n + 1)
    throw GenerateError("--agents " + std::to_string(o.agents) + ": a " + std::to_string(n) +
                        "-D team needs at least its " + std::to_string(n + 1) + " leaders");
  if (o.agents > 1000)
    throw GenerateError("--agents " + std::to_string(o.agents) +
                        ": at most 1000 (one process per agent)");
  for (auto [v, name] :
       {std::pair{o.spacing_m, "--spacing"}, {o.epsilon_m, "--epsilon"}, {o.delta_m, "--delta"}})
    if (!(v > 0.0) || !std::isfinite(v))
      throw GenerateError(std::string(name) + " must be > 0 and finite, found " + num(v, 4));
  if (!(o.comm_radius_m > 0.0))
    throw GenerateError("--comm-radius must be > 0, found " + num(o.comm_radius_m, 4));
  if (!(o.min_weight > 0.0) || !(o.min_weight <= 1.0 / (n + 1)))
    throw GenerateError("--min-weight must be in (0, 1/(n+1)] = (0, " + num(1.0 / (n + 1), 4) +
                        "], found " + num(o.min_weight, 4));
  if (n == 2 && !(o.altitude_m > 0.0))
    throw GenerateError("--altitude must be > 0, found " + num(o.altitude_m, 4));
  if (n == 3 && !(o.min_height_m >= 0.0))
    throw GenerateError("--min-height must be >= 0, found " + num(o.min_height_m, 4));
  if (o.spacing_m <= 2.0 * o.epsilon_m)
    throw GenerateError("--spacing " + num(o.spacing_m, 3) +
                        " m is not more than 2 epsilon = " + num(2.0 * o.epsilon_m, 3) +
                        " m: neighbouring vehicles' balls would touch in the reference");
  if (o.spacing_m <= 2.0 * (o.epsilon_m + o.delta_m))
    throw GenerateError("--spacing " + num(o.spacing_m, 3) + " m is not more than 2 (epsilon + " +
                        "delta) = " + num(2.0 * (o.epsilon_m + o.delta_m), 3) +
                        " m: two vehicles each delta from their places could collide, so "
                        "Theorem 1 fails in the reference itself (delta_max < delta)");
}

struct PlanText {
  std::string yaml;
  double scale = 1.0;
};

// One waypoint line; `rot` degrees about the vertical axis through the centroid.
std::string waypoint(double scale, double rot_deg, const Eigen::VectorXd& t, double duration,
                     const std::string& comment) {
  std::string s = "    - {scale: " + num(scale, 3);
  if (rot_deg != 0.0) s += ", rotate: " + num(rot_deg, 1);
  if (t.size() && t.norm() > 0.0) s += ", translate: " + vec(t, 2);
  if (duration > 0.0) s += ", duration: " + num(duration, 2);
  s += "}";
  if (!comment.empty()) s += "  # " + comment;
  return s + "\n";
}

// Seconds for the leaders to fly between two waypoint poses at the paper's
// peak speed (15/8 of the mean), never shorter than the paper's segment.
double segment_time(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) {
  const double L = (B - A).rowwise().norm().maxCoeff();
  return std::max(kPaperSegment_s, ceil_to(15.0 / 8.0 * L / kPeakSpeed_m_s, 0.25));
}

Eigen::MatrixXd pose(const Eigen::MatrixXd& P0, double s, double rot_deg,
                     const Eigen::VectorXd& t) {
  const Eigen::Index n = P0.cols();
  const Eigen::VectorXd c = P0.colwise().mean().transpose();
  Eigen::MatrixXd R = Eigen::MatrixXd::Identity(n, n);
  const double a = rot_deg * std::numbers::pi / 180.0;
  R.topLeftCorner(2, 2) << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  Eigen::MatrixXd P(P0.rows(), n);
  for (Eigen::Index i = 0; i < P0.rows(); ++i)
    P.row(i) = (c + t + s * R * (P0.row(i).transpose() - c)).transpose();
  return P;
}

PlanText plan_text(const Options& o, const Eigen::MatrixXd& P0, double scale) {
  const int n = o.dimension;
  PlanText p;
  p.scale = scale;
  std::ostringstream y;
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
  if (o.plan == PlanKind::kContract) {
    const double edge = (P0.row(1) - P0.row(0)).norm();
    const double side = std::max(0.01, round_to(edge * kPaperSquare_m / kPaperEdge_m, 0.01));
    Eigen::VectorXd tx = zero, txy = zero, ty = zero;
    tx(0) = side;
    txy(0) = side, txy(1) = side;
    ty(1) = side;
    const std::vector<std::pair<Eigen::VectorXd, double>> poses = {
        {zero, 1.0}, {zero, scale}, {tx, scale}, {txy, scale},
        {ty, scale}, {zero, scale}, {zero, 1.0}};
    double T = kPaperSegment_s;
    for (std::size_t k = 1; k < poses.size(); ++k)
      T = std::max(T, segment_time(pose(P0, poses[k - 1].second, 0, poses[k - 1].first),
                                   pose(P0, poses[k].second, 0, poses[k].first)));
    y << "# The paper's flight scaled to this team: contract to the lambda_min limit, fly a\n"
      << "# square of side " << num(side, 2)
      << " m (the paper's 1 m for a 4.72 m leading edge), expand.\n"
      << "# Segments last " << num(T, 2) << " s: the longest leader leg at a "
      << num(kPeakSpeed_m_s, 1) << " m/s peak speed.\n"
      << "plan:\n  segment_duration: " << num(T, 2) << "   # s\n  waypoints:\n";
    const char* notes[] = {"the reference",
                           "contracted to the lambda_min limit",
                           "first side of the square",
                           "second side",
                           "third side",
                           "closes the square",
                           "expand back to the reference"};
    for (std::size_t k = 0; k < poses.size(); ++k)
      y << waypoint(poses[k].second, 0.0, poses[k].first, 0.0, notes[k]);
  } else {
    const double step = kRotate_deg / kRotateSteps;
    y << "# Contract to the lambda_min limit, turn " << num(kRotate_deg, 0)
      << " degrees about the leading "
      << (n == 2 ? "triangle's" : "tetrahedron's vertical axis through its") << " centroid in "
      << kRotateSteps << " steps of " << num(step, 1)
      << " degrees\n# (leaders fly straight chords, and a chord between rotations a apart dips "
         "sigma_min(Q) to cos(a/2)),\n# then expand. Each segment lasts what its longest leader "
         "leg needs at a "
      << num(kPeakSpeed_m_s, 1) << " m/s peak.\n"
      << "plan:\n  segment_duration: " << num(kPaperSegment_s, 2) << "   # s\n  waypoints:\n";
    y << waypoint(1.0, 0.0, zero, 0.0, "the reference");
    Eigen::MatrixXd prev = pose(P0, 1.0, 0.0, zero);
    const auto go = [&](double s, double r, const std::string& c) {
      const Eigen::MatrixXd next = pose(P0, s, r, zero);
      y << waypoint(s, r, zero, segment_time(prev, next), c);
      prev = next;
    };
    go(scale, 0.0, "contracted to the lambda_min limit");
    for (int k = 1; k <= kRotateSteps; ++k) go(scale, step * k, k == 1 ? "turning" : "");
    go(1.0, kRotate_deg, "expanded, turned " + num(kRotate_deg, 0) + " degrees");
  }
  p.yaml = y.str();
  return p;
}

// delta_g > 0: a local-mode team, whose team.delta is the largest propagated
// bound and team.delta_local the options' delta.
std::string team_yaml(const Options& o, const Team& t, const std::string& cmd, const PlanText& plan,
                      double lambda_min, double delta_max, double delta_g = 0.0) {
  const int n = o.dimension;
  std::ostringstream y;
  y << "# " << o.agents << "-agent " << n << "-D team written by\n#   " << cmd << "\n"
    << "# (schema: docs/config.md; generator: docs/theory.md \"Generated teams\").\n"
    << "# Check it with:  continuum-plan check <this file>\n"
    << "team:\n  dimension: " << n << "\n  epsilon: " << num(o.epsilon_m, 3)
    << "        # m: radius of the ball enclosing one vehicle\n";
  if (delta_g > 0.0)
    y << "  delta: " << num(delta_g, 3)
      << "          # m: the largest global-deviation bound (amplification x delta_local)\n"
      << "  delta_local: " << num(o.delta_m, 3)
      << "    # m: bound on each vehicle's deviation from its local desired position\n";
  else
    y << "  delta: " << num(o.delta_m, 3)
      << "          # m: bound on each vehicle's deviation from its global desired position\n";
  if (n == 2)
    y << "  altitude: " << num(o.altitude_m, 3) << "       # m\n";
  else
    y << "  min_height: " << num(o.min_height_m, 3)
      << "     # m: lowest point of every vehicle's ball (grown by delta) above the ground\n";
  y << "  follower_mode: " << (o.follower_mode == FollowerMode::kLocal ? "local" : "global")
    << "\n\n";
  std::vector<int> fids;
  for (const auto& a : t.agents)
    if (a.role == Role::kFollower) fids.push_back(a.id);
  y << "# Leaders 1.." << n + 1 << ": a regular " << (n == 2 ? "triangle" : "tetrahedron")
    << " clearing every follower by " << num(kLeaderMarginSpacings * o.spacing_m, 2)
    << " m. Followers: "
    << (o.layout == Layout::kHex    ? (n == 2 ? "hexagonal" : "face-centred cubic")
        : o.layout == Layout::kGrid ? "square"
                                    : "random")
    << " layout, " << num(o.spacing_m, 2) << " m apart.\n"
    << "# Each follower's " << n + 1
    << " in-neighbours contain it; the weights are computed, never written:\n"
    << "# the comment after each follower gives them (min " << num(t.min_weight, 4)
    << "), lambda_min = " << num(lambda_min, 4) << ", delta_max = " << num(delta_max, 4)
    << " m,\n# local-communication amplification up to " << num(t.max_amplification, 3)
    << " (longest in-neighbour chain " << t.depth << ", longest link " << num(t.max_link_m, 2)
    << " m).\n";
  if (delta_g > 0.0)
    y << "# Local mode: each follower listens only to agents listed before it (an acyclic,\n"
      << "# layered graph), and lambda_min, delta_max are Theorem 1 with every follower's\n"
      << "# propagated bound A_i x delta_local (docs/theory.md section 6).\n";
  y << "agents:\n";
  for (const auto& a : t.agents) {
    y << "  - {id: " << a.id << ", role: " << (a.role == Role::kLeader ? "leader" : "follower")
      << ", position: " << vec(a.position_m);
    if (a.role == Role::kFollower) {
      y << ", neighbors: [" << ids(a.neighbors) << "]}  # w";
      for (int j : a.neighbors) y << " " << num(t.weights.at(a.id).at(j), 3);
      y << "\n";
    } else {
      y << "}\n";
    }
  }
  y << "\n" << plan.yaml << "\nsimulation: {}\ncontrol: {}\n";
  return y.str();
}

}  // namespace

namespace {

// The contraction the plan kind needs to reach lambda: the rotate plan's chords
// dip below the pose by cos(7.5 degrees).
double plan_factor(const Options& o) {
  return o.plan == PlanKind::kRotate
             ? std::cos(kRotate_deg / kRotateSteps / 2.0 * std::numbers::pi / 180.0)
             : 1.0;
}

// A local-mode team before its plan: layout, layered in-neighbours, bound.
struct LocalAttempt {
  std::vector<AgentSpec> agents;
  Layered layered;
  std::optional<Team> team;
  std::optional<LocalTheorem1> lt;
  double delta_g = 0.0;
  bool fits() const { return lt && lt->feasible && lt->lambda_min <= 1.0; }
};

LocalAttempt local_attempt(const Options& o) {
  const int n = o.dimension;
  LocalAttempt at;
  // 3-D: the loader keeps every ball grown by team.delta (the largest bound)
  // above min_height and apart on the ground, so the layout is redone until the
  // bound it was made for covers the one it gets.
  double guess = 2.0 * o.delta_m;
  for (int round = 0; round < 4; ++round) {
    const double dz = n == 3 ? guess : o.delta_m;
    Layout0 L = choose_layout(o, 2.0 * (o.epsilon_m + dz));
    if (n == 3) {
      double zmin = L.leaders.col(2).minCoeff();
      for (const auto& f : L.followers) zmin = std::min(zmin, f(2));
      const double lift =
          ceil_to(o.min_height_m + o.epsilon_m + dz + kHeightClearance_m - zmin, 0.1);
      L.leaders.col(2).array() += lift;
      for (auto& f : L.followers) f(2) = round_to(f(2) + lift, kRound_m);
      L.leaders = L.leaders.unaryExpr([](double v) { return round_to(v, kRound_m); });
    }
    at.agents.clear();
    for (int k = 0; k <= n; ++k)
      at.agents.push_back({k + 1, Role::kLeader, L.leaders.row(k).transpose(), {}});
    for (std::size_t i = 0; i < L.followers.size(); ++i)
      at.agents.push_back({static_cast<int>(n + 2 + i), Role::kFollower, L.followers[i], {}});
    at.layered = choose_layered_in_neighbours(at.agents, o.comm_radius_m, o.min_weight);
    at.team.reset();
    at.lt.reset();
    if (!at.layered.unplaced.empty()) return at;
    // Followers are renumbered in the order they were placed, so each one
    // listens only to agents listed (and numbered) before it.
    std::map<int, int> id_of;
    for (int k = 0; k <= n; ++k) id_of[k + 1] = k + 1;
    for (std::size_t i = 0; i < at.layered.order.size(); ++i)
      id_of[at.layered.order[i]] = static_cast<int>(n + 2 + i);
    std::vector<AgentSpec> renumbered(at.agents.begin(), at.agents.begin() + n + 1);
    for (int old_id : at.layered.order) {
      AgentSpec a = at.agents.at(static_cast<std::size_t>(old_id - 1));
      a.id = id_of.at(old_id);
      for (int j : at.layered.neighbours.at(old_id)) a.neighbors.push_back(id_of.at(j));
      std::sort(a.neighbors.begin(), a.neighbors.end());
      renumbered.push_back(std::move(a));
    }
    at.agents = std::move(renumbered);
    at.team = complete_team(n, at.agents, o.comm_radius_m, o.min_weight);
    at.lt = local_theorem1(Formation(n, at.team->agents), o.epsilon_m, o.delta_m);
    at.delta_g = ceil_to(at.lt->max_deviation_bound_m, 0.001);
    if (n == 2 || at.delta_g <= guess + 1e-12) return at;
    guess = at.delta_g;
  }
  return at;
}

bool attempt_fits(const Options& o) {
  try {
    const LocalAttempt at = local_attempt(o);
    return at.layered.unplaced.empty() && at.fits() &&
           at.lt->lambda_min / plan_factor(o) <= 1.0 - 0.002;
  } catch (const GenerateError&) {
    return false;
  }
}

// A wider spacing at which the team fits, none within 2.2 times the one asked
// for: the first of steps of 2 % (to 0.01 m) with the comm radius scaled with
// it, for a refusal's suggestion; with the radius kept, the smallest to 0.01 m.
std::optional<Options> wider_fit(const Options& o, const LocalAttempt& at, bool scale_radius) {
  double kappa = 1.0;
  if (at.lt) kappa = std::max(1.0, at.lt->lambda_min / plan_factor(o) / (1.0 - 0.002));
  Options w = o;
  for (int it = 0; it < 40; ++it) {
    w.spacing_m = ceil_to(o.spacing_m * kappa, 0.01);
    if (scale_radius && std::isfinite(o.comm_radius_m))
      w.comm_radius_m = ceil_to(o.comm_radius_m * kappa, 0.01);
    if (attempt_fits(w)) {
      // Back down to the smallest spacing that fits, to 0.01 m.
      for (Options less = w; !scale_radius && less.spacing_m - 0.01 > o.spacing_m;) {
        less.spacing_m = std::round((less.spacing_m - 0.01) * 100.0) / 100.0;
        if (!attempt_fits(less)) break;
        w = less;
      }
      return w;
    }
    kappa *= 1.02;
  }
  return std::nullopt;
}

// What would fit, for the refusal: the smallest comm radius (the layout
// unchanged), the smallest spacing (radius scaled with it), the largest delta.
std::string what_would_fit(const Options& o, const LocalAttempt& at) {
  std::string s;
  if (std::isfinite(o.comm_radius_m)) {
    double far = 0.0;
    for (const auto& a : at.agents)
      for (const auto& b : at.agents) far = std::max(far, (a.position_m - b.position_m).norm());
    Options w = o;
    w.comm_radius_m = far;
    if (attempt_fits(w)) {
      double lo = o.comm_radius_m, hi = far;
      for (int it = 0; it < 12 && hi - lo > 0.01; ++it) {
        w.comm_radius_m = 0.5 * (lo + hi);
        (attempt_fits(w) ? hi : lo) = w.comm_radius_m;
      }
      s += "; it would fit with --comm-radius " + num(ceil_to(hi, 0.01), 2) + " m";
    } else {
      s += "; no comm radius fits at this spacing";
    }
  }
  if (const auto w = wider_fit(o, at, true)) {
    s += std::string(s.find("would fit") == std::string::npos ? "; it would fit with"
                                                              : "; or with") +
         " --spacing " + num(w->spacing_m, 2) + " m" +
         (std::isfinite(o.comm_radius_m) ? " and --comm-radius " + num(w->comm_radius_m, 2) + " m"
                                         : std::string());
  }
  if (at.lt) {
    const double d = largest_delta_l(*at.lt, plan_factor(o) * (1.0 - 0.002));
    if (d > 0.0)
      s += std::string(s.find("would fit") == std::string::npos ? "; it would fit with"
                                                                : "; or with") +
           " --delta " + num(std::floor(d * 1000.0) / 1000.0, 3) + " m";
  }
  return s;
}

// The plan a generator keeps, contracted to `scale`, and what it reports of it.
void take_plan(Generated& g, const Options& o, const Formation& f, const PlanTrajectory& plan,
               const PlanTrajectory::MinSingular& ms, double scale, const std::string& text) {
  g.sigma_min = ms.value;
  g.sigma_min_time_s = ms.time_s;
  g.plan_scale = scale;
  g.yaml = text;
  for (const auto& P : plan.segment_end_positions()) {
    const Eigen::VectorXd sv =
        singular_values(affine_from_leaders(f.leading_simplex_reference(), P).Q);
    g.waypoint_sigma_min.push_back(sv(sv.size() - 1));
  }
  g.min_height_m = o.dimension == 2 ? o.altitude_m : lowest_ball(g.config).height_m;
}

Generated generate_local(const Options& o, const std::string& cmd) {
  const int n = o.dimension;
  Generated g;
  g.options = o;
  const LocalAttempt at = local_attempt(o);
  if (!at.layered.unplaced.empty()) {
    std::string list;
    for (std::size_t i = 0; i < at.layered.unplaced.size() && i < 8; ++i)
      list += (i ? ", " : "") + std::to_string(at.layered.unplaced[i]);
    throw UnfitError("local mode: " + std::to_string(at.layered.unplaced.size()) + " followers (" +
                         list + (at.layered.unplaced.size() > 8 ? ", ..." : "") +
                         ") have no layered in-neighbours: no simplex of agents placed before "
                         "them within the comm radius " +
                         num(o.comm_radius_m, 2) + " m contains them with every weight >= " +
                         num(o.min_weight, 3) + what_would_fit(o, at),
                     at.layered.unplaced.front());
  }
  const LocalTheorem1& lt = *at.lt;
  g.team = *at.team;
  const Formation f(n, g.team.agents);
  const double base = lt.lambda_min / plan_factor(o);
  if (!lt.feasible || base > 1.0) {
    const auto& q = lt.requirements[lt.binding];
    throw UnfitError(
        "local mode: the propagated bound does not fit Theorem 1: lambda_min " +
            num(lt.lambda_min, 4) + (plan_factor(o) < 1.0 ? " (/ cos 7.5 deg for the turn)" : "") +
            " > 1, set by " +
            (q.b == 0
                 ? "follower " + std::to_string(q.a) + "'s containment"
                 : "the separation of " + std::to_string(q.a) + " and " + std::to_string(q.b)) +
            " (amplification up to " + num(g.team.max_amplification, 3) + ", bound " +
            num(lt.max_deviation_bound_m, 3) + " m for delta_local " + num(o.delta_m, 3) + " m)" +
            what_would_fit(o, at),
        q.a);
  }
  g.lambda_min = lt.lambda_min;
  for (double s = ceil_to(base, 0.001); s <= 1.0 + 1e-9; s += 0.001) {
    const PlanText p = plan_text(o, f.leading_simplex_reference(), s);
    const std::string text =
        team_yaml(o, g.team, cmd, p, lt.lambda_min, lt.delta_l_max_m, at.delta_g);
    try {
      g.config = parse_team_config(yaml::load_string(text, "generated"));
    } catch (const yaml::ConfigError& e) {
      throw GenerateError(std::string("the generated configuration is invalid: ") + e.what());
    }
    // Judged on the file as written, as continuum-plan check will.
    const Formation written(g.config);
    const double lambda = local_theorem1(written, o.epsilon_m, o.delta_m).lambda_min;
    const PlanTrajectory plan(g.config.plan, written);
    const auto ms = plan.min_singular_value();
    if (ms.value < lambda) continue;
    g.lambda_min = lambda;
    g.delta_g_m = at.delta_g;
    take_plan(g, o, f, plan, ms, s, text);
    return g;
  }
  throw UnfitError(
      "local mode: no contraction in [lambda_min, 1] keeps sigma_min(Q) >= "
      "lambda_min = " +
      num(lt.lambda_min, 4) + " along the plan" + what_would_fit(o, at));
}

}  // namespace

Generated generate(const Options& o, const std::string& cmd) {
  validate(o);
  if (o.follower_mode == FollowerMode::kLocal && o.widen_spacing && !attempt_fits(o)) {
    std::optional<Options> w;
    try {
      w = wider_fit(o, local_attempt(o), false);
    } catch (const GenerateError&) {
    }
    if (w) {
      w->widen_spacing = false;
      Generated g = generate_local(*w, command_line(*w));
      g.requested_spacing_m = o.spacing_m;
      return g;
    }
  }
  if (o.follower_mode == FollowerMode::kLocal) return generate_local(o, cmd);
  const int n = o.dimension;
  Generated g;
  g.options = o;
  const double ground_sep = 2.0 * (o.epsilon_m + o.delta_m);
  Layout0 L = choose_layout(o, ground_sep);
  if (n == 3) {
    // Heights come from the deformation: lift the team so that the lowest
    // ball, grown by delta, clears min_height.
    double zmin = L.leaders.col(2).minCoeff();
    for (const auto& f : L.followers) zmin = std::min(zmin, f(2));
    const double lift =
        ceil_to(o.min_height_m + o.epsilon_m + o.delta_m + kHeightClearance_m - zmin, 0.1);
    L.leaders.col(2).array() += lift;
    for (auto& f : L.followers) f(2) = round_to(f(2) + lift, kRound_m);
    L.leaders = L.leaders.unaryExpr([](double v) { return round_to(v, kRound_m); });
  }
  std::vector<AgentSpec> agents;
  for (int k = 0; k <= n; ++k)
    agents.push_back({k + 1, Role::kLeader, L.leaders.row(k).transpose(), {}});
  for (std::size_t i = 0; i < L.followers.size(); ++i)
    agents.push_back({static_cast<int>(n + 2 + i), Role::kFollower, L.followers[i], {}});
  g.team = complete_team(n, agents, o.comm_radius_m, o.min_weight);

  const Formation f(n, g.team.agents);
  const Theorem1 t1 = theorem1(f, o.epsilon_m, o.delta_m);
  if (!t1.feasible)
    throw GenerateError("the generated reference fails Theorem 1 (delta_max " +
                        num(t1.delta_max, 4) + " m < delta " + num(o.delta_m, 4) + " m)");
  g.lambda_min = t1.lambda_min;
  const double base =
      o.plan == PlanKind::kRotate
          ? t1.lambda_min / std::cos(kRotate_deg / kRotateSteps / 2.0 * std::numbers::pi / 180.0)
          : t1.lambda_min;
  // Contract to lambda_min rounded up; one more thousandth per try until the
  // plan's sampled sigma_min clears lambda_min (rounding of the transforms).
  for (double s = ceil_to(base, 0.001); s <= 1.0 + 1e-9; s += 0.001) {
    const PlanText p = plan_text(o, f.leading_simplex_reference(), s);
    const std::string text = team_yaml(o, g.team, cmd, p, t1.lambda_min, t1.delta_max);
    try {
      g.config = parse_team_config(yaml::load_string(text, "generated"));
    } catch (const yaml::ConfigError& e) {
      throw GenerateError(std::string("the generated configuration is invalid: ") + e.what());
    }
    const PlanTrajectory plan(g.config.plan, f);
    const auto ms = plan.min_singular_value();
    if (ms.value < t1.lambda_min) continue;
    take_plan(g, o, f, plan, ms, s, text);
    return g;
  }
  throw GenerateError("no contraction in [lambda_min, 1] keeps sigma_min(Q) >= lambda_min = " +
                      num(t1.lambda_min, 4) + " along the plan");
}

}  // namespace continuum::teamgen
