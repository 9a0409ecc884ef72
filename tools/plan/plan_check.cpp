#include "plan_check.hpp"

#include <cmath>
#include <iomanip>
#include <limits>
#include <sstream>

#include "continuum/formation.hpp"
#include "continuum/safety.hpp"

namespace continuum::plan {

Report analyse(const TeamConfig& cfg) {
  Report r;
  r.cfg = &cfg;
  const std::vector<int> leaders = cfg.leader_ids();
  const continuum::PlanTrajectory plan(cfg.plan, leaders, cfg.leader_reference());
  r.duration_s = plan.duration_s();
  r.waypoint_times_s = plan.waypoint_times();
  const auto& ends = plan.segment_end_positions();
  for (std::size_t k = 1; k < ends.size(); ++k) {
    std::vector<double> len;
    for (Eigen::Index i = 0; i < ends[k].rows(); ++i)
      len.push_back((ends[k].row(i) - ends[k - 1].row(i)).norm());
    r.segment_lengths_m.push_back(len);
  }
  if (cfg.single_vehicle()) return r;

  const continuum::Formation f(cfg);
  r.t1 = continuum::theorem1(f, cfg.team.epsilon_m, cfg.team.delta_m);
  r.weights = f.weights();
  r.min_sv = plan.min_singular_value();
  const Eigen::MatrixXd P = plan.leader_positions(r.min_sv.time_s);
  for (Eigen::Index i = 0; i < P.rows(); ++i)
    for (Eigen::Index j = i + 1; j < P.rows(); ++j)
      r.tightest_edges.push_back({leaders[i], leaders[j], (P.row(i) - P.row(j)).norm()});
  r.local = continuum::local_comm_bound(f);
  if (cfg.team.follower_mode != continuum::FollowerMode::kLocal) {
    r.obstacle_clearance_m = continuum::plan_obstacle_clearance(
        plan, cfg.team.delta_m + cfg.team.epsilon_m, cfg.obstacles, &r.nearest_obstacle);
    r.satisfied =
        r.t1->feasible && r.t1->lambda_min <= r.min_sv.value && r.obstacle_clearance_m >= 0.0;
    return r;
  }
  const double eps = cfg.team.epsilon_m, delta_l = cfg.team.local_delta_m();
  r.lt = continuum::local_theorem1(f, eps, delta_l);
  const auto& lt = *r.lt;
  // The contraction the plan reaches, and never more than the reference's 1.
  const double sigma = std::min(1.0, r.min_sv.value);
  std::map<int, double> allowed;  // follower -> the deviation its requirements leave it (m)
  for (int id : f.follower_ids()) allowed[id] = std::numeric_limits<double>::infinity();
  for (const auto& q : lt.requirements) {
    const double room = sigma * q.distance_m - q.clearance_m;
    if (q.b == 0) {
      allowed[q.a] = std::min(allowed[q.a], room - delta_l);
      continue;
    }
    for (auto [me, other] : {std::pair{q.a, q.b}, std::pair{q.b, q.a}})
      if (allowed.count(me))
        allowed[me] = std::min(allowed[me], room - lt.deviation_bound_m.at(other));
  }
  r.worst_excess_m = -std::numeric_limits<double>::infinity();
  for (const auto& [id, room] : allowed) {
    const double excess = lt.deviation_bound_m.at(id) - room;
    if (excess > 0.0) r.unsafe_followers.push_back(id);
    if (excess > r.worst_excess_m) r.worst_excess_m = excess, r.worst_follower = id;
  }
  r.fit_delta_l_m = continuum::largest_delta_l(lt, sigma);
  r.fit_reference_scale = lt.lambda_min / sigma;
  r.fit_amplification = continuum::largest_follower_amplification(lt, sigma);
  r.obstacle_clearance_m =
      continuum::plan_obstacle_clearance(plan, lt.D_l_m, cfg.obstacles, &r.nearest_obstacle);
  r.satisfied = lt.feasible && lt.lambda_min <= r.min_sv.value && r.obstacle_clearance_m >= 0.0;
  return r;
}

namespace {

std::string requirement_text(const continuum::LocalRequirement& q) {
  std::ostringstream os;
  os << std::fixed << std::setprecision(4);
  if (q.b == 0)
    os << "containment of follower " << q.a << ": (eps + (A_" << q.a << " + 1) delta_l) / D_b,"
       << q.a << " with D_b," << q.a << " = " << q.distance_m << " m";
  else
    os << "separation " << q.a << "-" << q.b << ": (2 eps + (A_" << q.a << " + A_" << q.b
       << ") delta_l) / " << q.distance_m << " m";
  return os.str();
}

std::string ids(const std::vector<int>& v) {
  std::string s;
  for (int id : v) s += (s.empty() ? "" : ", ") + std::to_string(id);
  return s.empty() ? "none" : s;
}

std::string id_list(const std::vector<int>& v, std::size_t most = 12) {
  std::string s;
  for (std::size_t i = 0; i < v.size() && i < most; ++i)
    s += (s.empty() ? "" : ", ") + std::to_string(v[i]);
  if (v.size() > most) s += ", ... (" + std::to_string(v.size()) + " in all)";
  return s.empty() ? "none" : s;
}

// follower_mode local: the verdict of Theorem 1 with per-agent bounds.
void print_local(const Report& r, std::ostream& os) {
  const TeamConfig& c = *r.cfg;
  const auto& lt = *r.lt;
  std::vector<int> worst;
  for (const auto& [id, b] : lt.deviation_bound_m)
    if (!lt.leader_ids.count(id) && b >= lt.max_deviation_bound_m - 1e-12) worst.push_back(id);
  os << "\n            delta_local " << lt.delta_l_m
     << " m (each vehicle's bound on its deviation from its local desired position"
     << (c.team.delta_local_m ? "" : "; team.delta_local absent: team.delta") << ")\n"
     << "            global-deviation bound: leaders delta_local, follower i A_i x delta_local, "
        "up to "
     << lt.max_deviation_bound_m << " m (follower " << id_list(worst) << ")\n";
  os << "local T1    lambda_min " << lt.lambda_min << " (set by "
     << requirement_text(lt.requirements[lt.binding]) << "); delta_local_max " << lt.delta_l_max_m
     << " m\n";
  if (!c.obstacles.empty())
    os << "obstacles   " << c.obstacles.size() << "; bounding simplex (D_l = delta_local + eps) "
       << "clearance " << r.obstacle_clearance_m << " m (nearest: " << r.nearest_obstacle << ")"
       << (r.obstacle_clearance_m >= 0.0 ? "" : "  VIOLATED: the bounding simplex touches it")
       << "\n";
  if (r.satisfied) {
    os << "Theorem 1   satisfied in local mode: lambda_min " << lt.lambda_min << " <= sigma_min "
       << r.min_sv.value << "; every follower's bound fits (worst margin " << -r.worst_excess_m
       << " m, follower " << r.worst_follower << ")\n";
    if (lt.max_deviation_bound_m > c.team.delta_m)
      os << "            note: team.delta " << c.team.delta_m
         << " m is below the largest bound; the monitor judges global deviation against "
            "team.delta\n";
    return;
  }
  os << "Theorem 1   UNSAFE IN LOCAL MODE: ";
  if (!lt.feasible)
    os << "the reference itself fails (delta_local " << lt.delta_l_m << " m > delta_local_max "
       << lt.delta_l_max_m << " m)";
  else if (lt.lambda_min > r.min_sv.value)
    os << "lambda_min " << lt.lambda_min << " > sigma_min " << r.min_sv.value
       << " at t = " << r.min_sv.time_s << " s, short by " << lt.lambda_min - r.min_sv.value;
  else
    os << "the bounding simplex touches an obstacle";
  os << "\n";
  if (!r.unsafe_followers.empty())
    os << "            " << r.unsafe_followers.size() << " of " << c.follower_ids().size()
       << " followers cannot keep their bound: " << id_list(r.unsafe_followers)
       << "; the worst, follower " << r.worst_follower << ", may deviate "
       << lt.deviation_bound_m.at(r.worst_follower)
       << " m (A = " << lt.amplification.at(r.worst_follower) << ") where Theorem 1 leaves it "
       << lt.deviation_bound_m.at(r.worst_follower) - r.worst_excess_m << " m: over by "
       << r.worst_excess_m << " m\n";
  os << "            would fit: delta_local <= " << r.fit_delta_l_m
     << " m; or the reference (every spacing) scaled by " << r.fit_reference_scale
     << "; or in-neighbours with every follower's amplification <= ";
  if (std::isfinite(r.fit_amplification) && r.fit_amplification >= 2.0)
    os << r.fit_amplification;
  else if (r.fit_amplification >= 1.0)
    os << r.fit_amplification << " (below 2, which no in-neighbour graph reaches)";
  else
    os << "1 (none: the leaders' own bounds already fail)";
  os << "\n            (Romano et al. found the same in their local-communication flight: a "
        "local deviation bound does not bound the followers' global deviation)\n";
}

// JSON has no infinity; an unbounded quantity (D_b with no followers) is null.
nlohmann::json number(double v) { return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(); }

}  // namespace

void print_text(const Report& r, std::ostream& os) {
  const TeamConfig& c = *r.cfg;
  os << std::fixed << std::setprecision(4);
  os << "config      " << c.file << " (fingerprint " << continuum::fingerprint_hex(c.fingerprint)
     << ")\n";
  os << "team        " << c.agents.size() << (c.agents.size() == 1 ? " agent" : " agents")
     << ", dimension " << c.team.dimension << "; leaders " << ids(c.leader_ids()) << "; followers "
     << ids(c.follower_ids()) << "\n            epsilon " << c.team.epsilon_m << " m, delta "
     << c.team.delta_m << " m, " << (c.team.dimension == 3 ? "min_height " : "altitude ")
     << (c.team.dimension == 3 ? c.team.min_height_m : c.team.altitude_m) << " m, follower_mode "
     << (c.team.follower_mode == continuum::FollowerMode::kGlobal ? "global" : "local") << "\n";
  os << "plan        " << c.plan.waypoints.size() << " waypoints, " << r.duration_s << " s";
  if (c.plan.v_max_m_s) os << ", midpoint-speed variant v_max " << *c.plan.v_max_m_s << " m/s";
  os << "\n";
  for (std::size_t k = 0; k < r.segment_lengths_m.size(); ++k) {
    os << "  segment " << k + 1 << " -> waypoint " << k + 1 << " (arrive "
       << r.waypoint_times_s[k + 1] << " s): leader travel";
    for (double l : r.segment_lengths_m[k]) os << " " << l;
    os << " m\n";
  }
  if (!r.t1) {
    os << "Theorem 1   not applicable: a single-vehicle team has no leading triangle and no "
          "followers\n";
    return;
  }
  const auto& t = *r.t1;
  os << "D_s         " << t.D_s << " m  (min separation at t0)\n";
  os << "D_b         " << t.D_b << " m  (min follower distance to the leading simplex boundary)\n";
  os << "delta_max   " << t.delta_max << " m  (min{(D_s - 2 eps)/2, D_b - eps})\n";
  os << "lambda_min  " << t.lambda_min << "  ((delta + eps) / (delta_max + eps))\n";
  os << "weights\n";
  for (const auto& [fid, row] : r.weights) {
    os << "  follower " << fid << ":";
    for (const auto& [nid, w] : row) os << "  w_" << fid << "," << nid << " = " << w;
    os << "\n";
  }
  os << "sigma_min   " << r.min_sv.value << " at t = " << r.min_sv.time_s
     << " s  (smallest singular value of Q over the plan)\n";
  os << "edges      ";
  for (const auto& e : r.tightest_edges)
    os << "  " << e.a << "-" << e.b << " " << e.length_m << " m";
  os << "  (leader edges at that time)\n";
  os << "local comm  amplification " << r.local.max_amplification;
  for (const auto& [fid, a] : r.local.amplification)
    os << "  (follower " << fid << ": " << a << ")";
  if (r.lt) {
    print_local(r, os);
    return;
  }
  os << "\n            global-deviation bound " << r.local.max_amplification
     << " x delta = " << r.local.max_amplification * c.team.delta_m << " m\n";
  if (!c.obstacles.empty())
    os << "obstacles   " << c.obstacles.size()
       << "; bounding simplex (D_l = delta + eps) clearance " << r.obstacle_clearance_m
       << " m (nearest: " << r.nearest_obstacle << ")"
       << (r.obstacle_clearance_m >= 0.0 ? "" : "  VIOLATED: the bounding simplex touches it")
       << "\n";
  if (!t.feasible)
    os << "Theorem 1   VIOLATED: the reference configuration itself fails (lambda_min > 1 or "
          "delta_max <= 0)\n";
  else if (r.t1->lambda_min <= r.min_sv.value)
    os << "Theorem 1   satisfied: lambda_min " << t.lambda_min << " <= sigma_min " << r.min_sv.value
       << "\n";
  else
    os << "Theorem 1   VIOLATED: lambda_min " << t.lambda_min << " > sigma_min " << r.min_sv.value
       << " at t = " << r.min_sv.time_s << " s\n";
}

nlohmann::json to_json(const Report& r) {
  const TeamConfig& c = *r.cfg;
  nlohmann::json j;
  j["file"] = c.file;
  j["fingerprint"] = continuum::fingerprint_hex(c.fingerprint);
  j["dimension"] = c.team.dimension;
  j["epsilon"] = c.team.epsilon_m;
  j["delta"] = c.team.delta_m;
  j["follower_mode"] =
      c.team.follower_mode == continuum::FollowerMode::kGlobal ? "global" : "local";
  j["leaders"] = c.leader_ids();
  j["followers"] = c.follower_ids();
  j["plan_duration_s"] = r.duration_s;
  j["waypoint_times_s"] = r.waypoint_times_s;
  j["segment_lengths_m"] = r.segment_lengths_m;
  j["theorem1_applicable"] = r.t1.has_value();
  if (!r.t1) {
    for (const char* k : {"D_s", "D_b", "D_l", "delta_max", "lambda_min", "min_singular_value",
                          "min_singular_value_time", "theorem1_satisfied",
                          "local_comm_amplification", "local_comm_global_deviation_bound"})
      j[k] = nullptr;
    j["weights"] = nlohmann::json::object();
    j["local_comm_amplification_per_follower"] = nlohmann::json::object();
    j["tightest_leader_edges"] = nlohmann::json::array();
    return j;
  }
  const auto& t = *r.t1;
  j["D_s"] = number(t.D_s);
  j["D_b"] = number(t.D_b);
  j["D_l"] = number(t.D_l);
  j["delta_max"] = number(t.delta_max);
  j["lambda_min"] = number(t.lambda_min);
  j["reference_feasible"] = t.feasible;
  nlohmann::json w = nlohmann::json::object();
  for (const auto& [fid, row] : r.weights)
    for (const auto& [nid, v] : row) w[std::to_string(fid)][std::to_string(nid)] = v;
  j["weights"] = w;
  j["min_singular_value"] = r.min_sv.value;
  j["min_singular_value_time"] = r.min_sv.time_s;
  j["theorem1_satisfied"] = r.satisfied;
  nlohmann::json edges = nlohmann::json::array();
  for (const auto& e : r.tightest_edges)
    edges.push_back({{"from", e.a}, {"to", e.b}, {"length_m", e.length_m}});
  j["tightest_leader_edges"] = edges;
  nlohmann::json amp = nlohmann::json::object();
  for (const auto& [fid, a] : r.local.amplification) amp[std::to_string(fid)] = a;
  j["local_comm_amplification_per_follower"] = amp;
  j["local_comm_amplification"] = r.local.max_amplification;
  j["local_comm_global_deviation_bound"] =
      r.local.max_amplification * (r.lt ? r.lt->delta_l_m : c.team.delta_m);
  j["obstacle_clearance_m"] = number(r.obstacle_clearance_m);
  j["plan_safe"] = r.satisfied;
  if (!r.lt) return j;
  const auto& lt = *r.lt;
  j["delta_local"] = lt.delta_l_m;
  nlohmann::json bound = nlohmann::json::object();
  for (const auto& [id, b] : lt.deviation_bound_m) bound[std::to_string(id)] = b;
  j["local_deviation_bound_per_agent"] = bound;
  j["local_max_deviation_bound"] = lt.max_deviation_bound_m;
  j["local_lambda_min"] = number(lt.lambda_min);
  j["local_delta_max"] = number(lt.delta_l_max_m);
  j["local_D_l"] = lt.D_l_m;
  const auto& q = lt.requirements[lt.binding];
  j["local_binding"] = {{"kind", q.b == 0 ? "containment" : "separation"},
                        {"agents", q.b == 0 ? std::vector<int>{q.a} : std::vector<int>{q.a, q.b}},
                        {"distance_m", q.distance_m}};
  j["local_verdict"] = r.satisfied ? "safe" : "unsafe in local mode";
  j["local_unsafe_followers"] = r.unsafe_followers;
  j["local_worst_follower"] = r.worst_follower;
  j["local_worst_excess_m"] = number(r.worst_excess_m);
  j["local_fit"] = {{"delta_local_m", number(r.fit_delta_l_m)},
                    {"reference_scale", number(r.fit_reference_scale)},
                    {"max_follower_amplification", number(r.fit_amplification)}};
  return j;
}

// ------------------------------------------------------------------ design

void print_design(const continuum::MissionFile& mf, const continuum::Design& d, std::ostream& os) {
  const auto& m = mf.mission;
  os << std::fixed << std::setprecision(4);
  os << "mission     " << mf.team.file << ": " << m.agents.size() << " agents, "
     << (m.follower_mode == continuum::FollowerMode::kLocal ? "local" : "global") << " followers, "
     << m.steps.size() << " steps, " << m.obstacles.size() << " obstacles\n";
  os << "delta(v)    " << m.characterisation.source << ":";
  for (std::size_t i = 0; i < m.characterisation.v_m_s.size(); ++i)
    os << " " << m.characterisation.v_m_s[i] << "->" << m.characterisation.delta_m[i];
  os << " (m/s -> m)\n";
  os << "reference   scale " << d.reference_scale << "; delta_max " << d.delta_max_m
     << " m; amplification " << d.amplification << "\n";
  if (!d.feasible) {
    os << "REFUSED     " << continuum::to_string(d.refused_by) << ": " << d.reason << "\n";
    return;
  }
  os << "plan        v_max " << d.v_max_m_s << " m/s (limited by "
     << continuum::to_string(d.binding) << "), delta_l " << d.delta_l_m << " m, delta_g "
     << d.delta_g_m << " m\n";
  os << "Theorem 1   lambda_min " << d.lambda_min << " <= sigma_min " << d.min_sigma << " (margin "
     << d.min_sigma - d.lambda_min << ")\n";
  if (!m.obstacles.empty())
    os << "obstacles   bounding simplex clearance " << d.min_clearance_m << " m\n";
  os << "duration    " << d.duration_s << " s, " << d.segments.size() << " segments\n";
  os << "  seg step   T (s)  v (m/s)  delta_l  sigma_min  margin  clearance  binding\n";
  for (std::size_t k = 0; k < d.segments.size(); ++k) {
    const auto& s = d.segments[k];
    os << "  " << std::setw(3) << k + 1 << " " << std::setw(4) << s.step << " " << std::setw(7)
       << s.duration_s << " " << std::setw(8) << s.peak_speed_m_s << " " << std::setw(8)
       << s.delta_l_m << " " << std::setw(10) << s.sigma_min << " " << std::setw(7)
       << s.sigma_min - s.lambda_min << " " << std::setw(10)
       << (std::isfinite(s.obstacle_clearance_m) ? s.obstacle_clearance_m : 0.0) << "  "
       << continuum::to_string(s.binding) << "\n";
  }
}

nlohmann::json design_json(const continuum::MissionFile& mf, const continuum::Design& d,
                           const std::string& output) {
  nlohmann::json j;
  j["mission"] = mf.team.file;
  j["feasible"] = d.feasible;
  j["reason"] = d.reason;
  j["refused_by"] =
      d.feasible ? nlohmann::json() : nlohmann::json(continuum::to_string(d.refused_by));
  j["shortfall"] = d.feasible ? nlohmann::json() : nlohmann::json(d.shortfall);
  j["reference_scale"] = d.reference_scale;
  j["amplification"] = d.amplification;
  j["delta_max"] = d.delta_max_m;
  if (!d.feasible) return j;
  j["output"] = output;
  j["v_max_m_s"] = d.v_max_m_s;
  j["delta_l"] = d.delta_l_m;
  j["delta_g"] = d.delta_g_m;
  j["lambda_min"] = d.lambda_min;
  j["min_singular_value"] = d.min_sigma;
  j["obstacle_clearance_m"] = number(d.min_clearance_m);
  j["binding"] = continuum::to_string(d.binding);
  j["duration_s"] = d.duration_s;
  double min_sep = std::numeric_limits<double>::infinity();
  for (std::size_t a = 0; a < d.agents.size(); ++a)
    for (std::size_t b = a + 1; b < d.agents.size(); ++b)
      min_sep = std::min(min_sep, (d.agents[a].position_m - d.agents[b].position_m).norm());
  j["reference_separation_m"] = min_sep;
  nlohmann::json segs = nlohmann::json::array();
  for (const auto& s : d.segments)
    segs.push_back({{"step", s.step},
                    {"duration_s", s.duration_s},
                    {"peak_speed_m_s", s.peak_speed_m_s},
                    {"delta_l", s.delta_l_m},
                    {"sigma_min", s.sigma_min},
                    {"lambda_min", s.lambda_min},
                    {"theorem1_margin", s.sigma_min - s.lambda_min},
                    {"obstacle_clearance_m", number(s.obstacle_clearance_m)},
                    {"nearest_obstacle", s.nearest_obstacle},
                    {"binding", continuum::to_string(s.binding)}});
  j["segments"] = segs;
  return j;
}

std::string design_header(const std::string& mission_file, const Design& d,
                          const std::string& output) {
  std::ostringstream header;
  header << "Designed by continuum-plan design from " << mission_file << ".\n"
         << d.reason << "; flight " << d.duration_s << " s.\n"
         << "Check it with: continuum-plan check " << output;
  return header.str();
}

}  // namespace continuum::plan
