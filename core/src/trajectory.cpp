#include "continuum/trajectory.hpp"

#include <Eigen/LU>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <utility>

#include "continuum/safety.hpp"

namespace continuum {

// ---------------------------------------------------------------- Quintic

Quintic::Quintic(Eigen::VectorXd p0_in, Eigen::VectorXd pf_in, double T_in)
    : p0(std::move(p0_in)), pf(std::move(pf_in)), T(T_in) {
  if (!(T > 0.0) || !std::isfinite(T))
    throw std::invalid_argument("quintic: duration must be positive and finite");
  if (p0.size() != pf.size()) throw std::invalid_argument("quintic: p0 and pf sizes differ");
}

Quintic Quintic::midpoint_speed(const Eigen::VectorXd& p0, const Eigen::VectorXd& direction_unit,
                                double v_max_m_s, double T) {
  if (!(v_max_m_s >= 0.0) || !std::isfinite(v_max_m_s))
    throw std::invalid_argument("quintic: v_max must be finite and >= 0");
  if (direction_unit.size() != p0.size())
    throw std::invalid_argument("quintic: direction has the wrong dimension");
  if (v_max_m_s == 0.0) return Quintic(p0, p0, T);
  const double norm = direction_unit.norm();
  if (!(norm > 0.0)) throw std::invalid_argument("quintic: v_max > 0 needs a non-zero direction");
  // Peak speed 15 L / (8 T) at T/2.
  const double L = 8.0 * v_max_m_s * T / 15.0;
  return Quintic(p0, p0 + (L / norm) * direction_unit, T);
}

double Quintic::blend(double u) {
  u = std::clamp(u, 0.0, 1.0);
  return u * u * u * (10.0 + u * (-15.0 + 6.0 * u));
}

double Quintic::blend_rate(double u) {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  return 30.0 * u * u * (1.0 - u) * (1.0 - u);
}

double Quintic::blend_accel(double u) {
  if (u <= 0.0 || u >= 1.0) return 0.0;
  return 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u);
}

Eigen::VectorXd Quintic::position(double t) const { return p0 + blend(t / T) * (pf - p0); }
Eigen::VectorXd Quintic::velocity(double t) const { return (blend_rate(t / T) / T) * (pf - p0); }
Eigen::VectorXd Quintic::acceleration(double t) const {
  return (blend_accel(t / T) / (T * T)) * (pf - p0);
}
double Quintic::length() const { return (pf - p0).norm(); }
double Quintic::peak_speed() const { return 15.0 / 8.0 * length() / T; }

double Quintic::duration_for_peak_speed(double length_m, double peak_speed_m_s) {
  return 15.0 / 8.0 * length_m / peak_speed_m_s;
}

// --------------------------------------------------------- PlanTrajectory

PlanTrajectory::PlanTrajectory(const PlanSpec& plan, const Formation& formation)
    : PlanTrajectory(plan, formation.leader_ids(), formation.leading_simplex_reference()) {}

PlanTrajectory::PlanTrajectory(const PlanSpec& plan, std::vector<int> leader_ids,
                               Eigen::MatrixXd P0)
    : ids_(std::move(leader_ids)), P0_(std::move(P0)) {
  const auto L = static_cast<Eigen::Index>(ids_.size());
  const Eigen::Index n = P0_.cols();
  if (L == 0 || n < 1 || P0_.rows() != L)
    throw std::invalid_argument("plan: P0 needs one row per leader and at least one column");
  if (plan.waypoints.empty()) throw std::invalid_argument("plan: no waypoint");
  if (plan.v_max_m_s && (!(*plan.v_max_m_s >= 0.0) || !std::isfinite(*plan.v_max_m_s)))
    throw std::invalid_argument("plan: v_max_m_s must be finite and >= 0");

  if (L == n + 1) {
    // Degenerate reference leaders are an error, not "no transformation".
    (void)affine_from_leaders(P0_, P0_);
    const Eigen::Index m = n + 1;
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(n * m, n * n + n);
    for (Eigen::Index k = 0; k < n; ++k) {
      M.block(k * m, k * n, m, n) = P0_;
      M.block(k * m, n * n + k, m, 1).setOnes();
    }
    affine_inv_ = M.fullPivLu().inverse();
    affine_ok_ = true;
  }

  std::vector<Eigen::MatrixXd> given;
  for (std::size_t k = 0; k < plan.waypoints.size(); ++k) {
    const PlanWaypoint& wp = plan.waypoints[k];
    const std::string where = "plan: waypoint " + std::to_string(k);
    if (wp.leaders.size() != ids_.size())
      throw std::invalid_argument(where + " gives " + std::to_string(wp.leaders.size()) +
                                  " leader positions, the team has " + std::to_string(ids_.size()) +
                                  " leaders");
    Eigen::MatrixXd P(L, n);
    for (Eigen::Index i = 0; i < L; ++i) {
      auto it = wp.leaders.find(ids_[i]);
      if (it == wp.leaders.end())
        throw std::invalid_argument(where + " lacks leader " + std::to_string(ids_[i]));
      if (it->second.size() != n || !it->second.allFinite())
        throw std::invalid_argument(where + ": leader " + std::to_string(ids_[i]) +
                                    " position must be " + std::to_string(n) + " finite numbers");
      P.row(i) = it->second.transpose();
    }
    if (!(wp.hold_s >= 0.0) || !std::isfinite(wp.hold_s))
      throw std::invalid_argument(where + ": hold_s must be finite and >= 0");
    given.push_back(std::move(P));
  }

  double t = 0.0;
  ends_.push_back(given[0]);
  arrive_.push_back(0.0);
  t += plan.waypoints[0].hold_s;
  depart_.push_back(t);
  for (std::size_t k = 1; k < given.size(); ++k) {
    const PlanWaypoint& wp = plan.waypoints[k];
    const double T = plan.segment_time_s(k);
    if (!(T > 0.0) || !std::isfinite(T))
      throw std::invalid_argument("plan: waypoint " + std::to_string(k) +
                                  ": segment duration must be positive and finite");
    Segment s;
    s.t_start = t;
    s.T = T;
    s.from = ends_.back();
    if (plan.v_max_m_s) {
      s.to = s.from;
      for (Eigen::Index i = 0; i < L; ++i) {
        const Eigen::VectorXd dir = (given[k].row(i) - given[k - 1].row(i)).transpose();
        if (dir.norm() > 1e-12)  // coincident waypoints: this leader holds
          s.to.row(i) = Quintic::midpoint_speed(s.from.row(i).transpose(), dir, *plan.v_max_m_s, T)
                            .pf.transpose();
      }
    } else {
      s.to = given[k];
    }
    t += T;
    arrive_.push_back(t);
    ends_.push_back(s.to);
    segs_.push_back(std::move(s));
    t += wp.hold_s;
    depart_.push_back(t);
  }
}

double PlanTrajectory::duration_s() const { return depart_.back(); }

const PlanTrajectory::Segment* PlanTrajectory::locate(double t, double* tau,
                                                      int* rest_waypoint) const {
  t = std::clamp(t, 0.0, duration_s());
  // Last waypoint reached by t.
  const auto it = std::upper_bound(arrive_.begin(), arrive_.end(), t);
  const auto k = static_cast<std::size_t>(std::distance(arrive_.begin(), it) - 1);
  if (k + 1 < arrive_.size() && t >= depart_[k]) {
    *tau = t - depart_[k];
    return &segs_[k];
  }
  *rest_waypoint = static_cast<int>(k);
  return nullptr;
}

int PlanTrajectory::segment_index(double t) const {
  if (t < 0.0 || t >= duration_s()) return -1;
  double tau = 0.0;
  int rest = 0;
  const Segment* s = locate(t, &tau, &rest);
  return s ? static_cast<int>(s - segs_.data()) + 1 : -1;
}

Eigen::MatrixXd PlanTrajectory::leader_positions(double t) const {
  double tau = 0.0;
  int rest = 0;
  const Segment* s = locate(t, &tau, &rest);
  if (!s) return ends_[rest];
  return s->from + Quintic::blend(tau / s->T) * (s->to - s->from);
}

Eigen::MatrixXd PlanTrajectory::leader_velocities(double t) const {
  double tau = 0.0;
  int rest = 0;
  const Segment* s = locate(t, &tau, &rest);
  if (!s) return Eigen::MatrixXd::Zero(P0_.rows(), P0_.cols());
  return (Quintic::blend_rate(tau / s->T) / s->T) * (s->to - s->from);
}

Eigen::MatrixXd PlanTrajectory::leader_accelerations(double t) const {
  double tau = 0.0;
  int rest = 0;
  const Segment* s = locate(t, &tau, &rest);
  if (!s) return Eigen::MatrixXd::Zero(P0_.rows(), P0_.cols());
  return (Quintic::blend_accel(tau / s->T) / (s->T * s->T)) * (s->to - s->from);
}

Affine PlanTrajectory::affine_of(const Eigen::MatrixXd& P) const {
  if (!affine_ok_)
    throw std::logic_error("plan: no affine transformation with " + std::to_string(ids_.size()) +
                           " leaders in " + std::to_string(P0_.cols()) + "-D (needs " +
                           std::to_string(P0_.cols() + 1) + ")");
  const Eigen::Index n = P0_.cols();
  const Eigen::VectorXd x = affine_inv_ * Eigen::Map<const Eigen::VectorXd>(P.data(), P.size());
  Affine a;
  a.Q.resize(n, n);
  for (Eigen::Index r = 0; r < n; ++r)
    for (Eigen::Index c = 0; c < n; ++c) a.Q(r, c) = x(r * n + c);
  a.d = x.tail(n);
  return a;
}

Affine PlanTrajectory::affine(double t) const { return affine_of(leader_positions(t)); }

// The leader-to-(Q, d) map is linear, so the rates are the same map applied
// to the leaders' velocities.
Affine PlanTrajectory::affine_rate(double t) const { return affine_of(leader_velocities(t)); }

PlanTrajectory::MinSingular PlanTrajectory::min_singular_value() const {
  if (!affine_ok_) (void)affine_of(P0_);  // throws the explanatory logic_error
  const auto sigma_min = [](const Eigen::MatrixXd& Q) {
    const Eigen::VectorXd s = singular_values(Q);
    return s(s.size() - 1);
  };
  MinSingular best{std::numeric_limits<double>::infinity(), 0.0};
  for (std::size_t k = 0; k < ends_.size(); ++k) {
    const double v = sigma_min(affine_of(ends_[k]).Q);
    if (v < best.value) best = {v, arrive_[k]};
  }
  for (const Segment& s : segs_) {
    const Eigen::MatrixXd Qa = affine_of(s.from).Q;
    const Eigen::MatrixXd dQ = affine_of(s.to).Q - Qa;
    const auto f = [&](double u) { return sigma_min(Qa + Quintic::blend(u) * dQ); };
    constexpr int N = kMinSingularSamples;
    int jbest = 0;
    double vbest = std::numeric_limits<double>::infinity();
    for (int j = 0; j < N; ++j) {
      const double v = f(static_cast<double>(j) / (N - 1));
      if (v < vbest) vbest = v, jbest = j;
    }
    // Golden-section search on the bracket around the best sample.
    double a = static_cast<double>(std::max(jbest - 1, 0)) / (N - 1);
    double b = static_cast<double>(std::min(jbest + 1, N - 1)) / (N - 1);
    const double g = (std::sqrt(5.0) - 1.0) / 2.0;
    double c = b - g * (b - a), d = a + g * (b - a);
    double fc = f(c), fd = f(d);
    while (b - a > 1e-10) {
      if (fc < fd) {
        b = d, d = c, fd = fc;
        c = b - g * (b - a), fc = f(c);
      } else {
        a = c, c = d, fc = fd;
        d = a + g * (b - a), fd = f(d);
      }
    }
    const double u = 0.5 * (a + b);
    double v = f(u), ubest = u;
    const double usample = static_cast<double>(jbest) / (N - 1);
    if (vbest < v) v = vbest, ubest = usample;
    if (v < best.value) best = {v, s.t_start + ubest * s.T};
  }
  return best;
}

}  // namespace continuum
