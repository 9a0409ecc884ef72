#include "continuum/monitor/team_view.hpp"

#include <cmath>
#include <cstdio>

namespace continuum::monitor {
namespace {

namespace fx = record::foxglove;
using monitor::Constraint;
using nlohmann::json;

// Leaders warm, followers cool: the colours of continuum-plot's figures.
constexpr fx::Rgba kLeader{0.95, 0.55, 0.1, 0.85};
constexpr fx::Rgba kFollower{0.2, 0.5, 1.0, 0.85};
constexpr fx::Rgba kLabel{1.0, 1.0, 1.0, 1.0};
constexpr fx::Rgba kSimplexEdge{0.95, 0.55, 0.1, 1.0};
constexpr fx::Rgba kSimplexFace{0.95, 0.55, 0.1, 0.12};
constexpr fx::Rgba kEdge{0.7, 0.7, 0.7, 0.8};
constexpr fx::Rgba kRegion{0.9, 0.2, 0.2, 0.9};
constexpr fx::Rgba kObstacle{0.5, 0.5, 0.5, 0.5};

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }

json nullable_number() { return {{"type", {"number", "null"}}}; }

json team_margins_schema() {
  json p = {{"time_s", {{"type", "number"}}},
            {"plan_time_s", nullable_number()},
            {"judged", {{"type", "boolean"}}}};
  for (const Constraint c : monitor::kConstraints)
    p[std::string(monitor::to_string(c)) + "_m"] = nullable_number();
  p["sigma_min_q"] = nullable_number();
  json required = json::array();
  for (const auto& [k, v] : p.items()) required.push_back(k);
  return {{"title", "continuum.TeamMargins"},
          {"description",
           "The smallest margin over the team of each constraint (m, < 0: violated) and the "
           "smallest singular value of the leaders' Q"},
          {"type", "object"},
          {"properties", p},
          {"required", required}};
}

const std::vector<std::string> kAgentFields = {
    "containment_distance_m", "containment_margin_m", "nearest_m",
    "collision_margin_m",     "local_deviation_m",    "local_margin_m",
    "global_deviation_m",     "global_margin_m",      "obstacle_margin_m"};

json agent_margins_schema() {
  json p = {{"time_s", {{"type", "number"}}},
            {"plan_time_s", nullable_number()},
            {"leader", {{"type", "boolean"}}}};
  for (const auto& f : kAgentFields) p[f] = nullable_number();
  json required = json::array();
  for (const auto& [k, v] : p.items()) required.push_back(k);
  return {{"title", "continuum.AgentMargins"},
          {"description",
           "One agent's distances (m): to the containment boundary, to its nearest neighbour, "
           "from its local and global desired positions, and each constraint's margin"},
          {"type", "object"},
          {"properties", p},
          {"required", required}};
}

std::string frame_of(int id) { return "agent_" + std::to_string(id); }

// A simplex's vertices (rows, 2-D lifted to the altitude, or 3-D).
std::vector<Vec3> vertices(const Eigen::MatrixXd& rows, double altitude_m) {
  std::vector<Vec3> v;
  for (Eigen::Index i = 0; i < rows.rows(); ++i)
    v.emplace_back(rows(i, 0), rows(i, 1), rows.cols() > 2 ? rows(i, 2) : altitude_m);
  return v;
}

// Every edge of a simplex (a triangle's three, a tetrahedron's six) as a line list.
std::vector<Vec3> simplex_edges(const std::vector<Vec3>& v) {
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t j = i + 1; j < v.size(); ++j) {
      out.push_back(v[i]);
      out.push_back(v[j]);
    }
  return out;
}

// Every face of a simplex as triangles (one for a triangle, four for a tetrahedron).
std::vector<Vec3> simplex_faces(const std::vector<Vec3>& v) {
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < v.size(); ++i)
    for (std::size_t j = i + 1; j < v.size(); ++j)
      for (std::size_t k = j + 1; k < v.size(); ++k) {
        out.push_back(v[i]);
        out.push_back(v[j]);
        out.push_back(v[k]);
      }
  return out;
}

std::string format_m(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

}  // namespace

std::uint64_t to_ns(double time_s) {
  if (!std::isfinite(time_s) || time_s <= 0.0) return 0;
  return static_cast<std::uint64_t>(std::llround(time_s * 1e9));
}

TeamView::TeamView(record::Sink& sink, const monitor::Evaluator& ev, Options opt)
    : sink_(sink), ev_(ev), opt_(opt) {
  tf_ = sink_.add_channel(fx::frame_transforms_channel("/tf"));
  scene_ = sink_.add_channel(fx::scene_update_channel("/scene"));
  margins_ = sink_.add_channel(
      fx::json_channel("/monitor/margins", "continuum.TeamMargins", team_margins_schema()));
  const json agent_schema = agent_margins_schema();
  for (const int id : ev_.ids())
    agent_[id] = sink_.add_channel(fx::json_channel("/monitor/agent/" + std::to_string(id),
                                                    "continuum.AgentMargins", agent_schema));
  log_ = sink_.add_channel(fx::log_channel("/monitor/log"));
}

void TeamView::write_json(std::uint16_t channel, std::uint64_t t_ns, const std::string& s) {
  sink_.write(
      channel, t_ns, t_ns,
      std::span<const std::uint8_t>(reinterpret_cast<const std::uint8_t*>(s.data()), s.size()));
}

void TeamView::on_event(double time_s, fx::LogLevel level, const std::string& message) {
  const auto t = to_ns(time_s);
  write_json(log_, t, fx::log(t, level, "continuum-monitor", message));
}

void TeamView::on_sample(const monitor::Sample& s, const monitor::Evaluation& e) {
  const auto t = to_ns(e.time_s);
  std::vector<fx::FrameTransform> frames;
  for (const auto& [id, a] : s.agents)
    // The attitude is the simulator's: an agent's state carries none.
    frames.push_back({"world", frame_of(id), a.position_m,
                      a.attitude ? a.attitude->normalized() : Quat::Identity()});
  write_json(tf_, t, fx::frame_transforms(t, frames));

  json team = {{"time_s", e.time_s},
               {"plan_time_s", number(e.plan_time_s)},
               {"judged", e.judged},
               {"sigma_min_q", number(e.min_singular_value)}};
  for (const Constraint c : monitor::kConstraints) {
    double worst = monitor::kNan;
    for (const auto& r : e.agents) {
      const double m = r.margin(c);
      if (std::isfinite(m) && !(m >= worst)) worst = m;
    }
    team[std::string(monitor::to_string(c)) + "_m"] = ev_.applicable(c) ? number(worst) : nullptr;
  }
  write_json(margins_, t, team.dump());
  for (const auto& r : e.agents) {
    const auto ch = agent_.find(r.id);
    if (ch == agent_.end()) continue;
    const json a = {{"time_s", e.time_s},
                    {"plan_time_s", number(e.plan_time_s)},
                    {"leader", r.leader},
                    {"containment_distance_m", number(r.containment_distance_m)},
                    {"containment_margin_m", number(r.containment_margin_m)},
                    {"nearest_m", number(r.nearest_m)},
                    {"collision_margin_m", number(r.collision_margin_m)},
                    {"local_deviation_m", number(r.local_deviation_m)},
                    {"local_margin_m", number(r.local_margin_m)},
                    {"global_deviation_m", number(r.global_deviation_m)},
                    {"global_margin_m", number(r.global_margin_m)},
                    {"obstacle_margin_m", number(r.obstacle_margin_m)}};
    write_json(ch->second, t, a.dump());
  }
  if (!last_scene_s_ || e.time_s - *last_scene_s_ >= opt_.scene_period_s - 1e-9) {
    write_scene(s, e, t);
    last_scene_s_ = e.time_s;
  }
  note_transitions(e);
}

void TeamView::write_scene(const monitor::Sample& s, const monitor::Evaluation& e,
                           std::uint64_t t) {
  const TeamConfig& cfg = ev_.config();
  const double eps = cfg.team.epsilon_m;
  std::vector<json> entities;
  for (const auto& [id, a] : s.agents) {
    const bool leader = ev_.is_leader(id);
    auto v = fx::entity(t, frame_of(id), "vehicle/" + std::to_string(id), true);
    v["spheres"].push_back(fx::sphere(Vec3::Zero(), 2.0 * eps, leader ? kLeader : kFollower));
    v["texts"].push_back(fx::text(Vec3(0, 0, eps + 0.15), std::to_string(id), 14, kLabel));
    v["metadata"].push_back({{"key", "role"}, {"value", leader ? "leader" : "follower"}});
    entities.push_back(std::move(v));
  }
  auto at = [&](int id) { return s.agents.at(id).position_m; };
  const double altitude = cfg.team.dimension == 2 ? cfg.team.altitude_m : 0.0;
  if (ev_.has_formation()) {
    std::vector<Vec3> leaders;
    for (const int id : cfg.leader_ids())
      if (s.agents.count(id)) leaders.push_back(at(id));
    auto l = fx::entity(t, "world", "leaders");
    if (leaders.size() >= 3) {
      l["lines"].push_back(
          fx::line(fx::LineType::kList, simplex_edges(leaders), 2.0, kSimplexEdge));
      l["triangles"].push_back(fx::triangles(simplex_faces(leaders), kSimplexFace));
    }
    entities.push_back(std::move(l));
    std::vector<Vec3> edges;
    for (const auto& spec : cfg.agents) {
      if (!s.agents.count(spec.id)) continue;
      for (const int n : spec.neighbors)
        if (s.agents.count(n)) {
          edges.push_back(at(n));
          edges.push_back(at(spec.id));
        }
    }
    auto g = fx::entity(t, "world", "edges");
    if (!edges.empty()) g["lines"].push_back(fx::line(fx::LineType::kList, edges, 1.0, kEdge));
    entities.push_back(std::move(g));
    auto r = fx::entity(t, "world", "region");
    if (std::isfinite(e.plan_time_s)) {
      const auto region = vertices(ev_.bounding_simplex_at(e.plan_time_s), altitude);
      r["lines"].push_back(fx::line(fx::LineType::kList, simplex_edges(region), 1.5, kRegion));
    }
    entities.push_back(std::move(r));
  }
  if (!cfg.obstacles.empty()) {
    auto o = fx::entity(t, "world", "obstacles");
    for (const auto& ob : cfg.obstacles) {
      const Eigen::MatrixXd& v = ob.shape.vertices;
      if (v.cols() == 3) {
        const Eigen::Vector3d lo = v.colwise().minCoeff(), hi = v.colwise().maxCoeff();
        o["cubes"].push_back(fx::cube((lo + hi) / 2.0, hi - lo, kObstacle));
      } else {
        // A 2-D obstacle is a prism of infinite height: drawn from the ground
        // to twice the team's altitude.
        const double top = 2.0 * cfg.team.altitude_m;
        std::vector<Vec3> faces, outline;
        for (Eigen::Index i = 0; i < v.rows(); ++i) {
          const Eigen::Index j = (i + 1) % v.rows();
          const Vec3 a0(v(i, 0), v(i, 1), 0.0), a1(v(i, 0), v(i, 1), top);
          const Vec3 b0(v(j, 0), v(j, 1), 0.0), b1(v(j, 0), v(j, 1), top);
          faces.insert(faces.end(), {a0, b0, b1, a0, b1, a1});
          outline.insert(outline.end(), {a0, b0, a1, b1, a0, a1});
        }
        o["triangles"].push_back(fx::triangles(faces, kObstacle));
        o["lines"].push_back(fx::line(fx::LineType::kList, outline, 1.0, {0.3, 0.3, 0.3, 1.0}));
      }
    }
    entities.push_back(std::move(o));
  }
  write_json(scene_, t, fx::scene_update(entities));
  ++scenes_;
}

void TeamView::note_transitions(const monitor::Evaluation& e) {
  if (e.judged != judged_) {
    on_event(e.time_s, fx::LogLevel::kInfo,
             e.judged ? "mission phase: judging begins" : "mission phase: judging ends");
    judged_ = e.judged;
  }
  if (!e.judged) return;
  for (const Constraint c : monitor::kConstraints) {
    if (!ev_.applicable(c)) continue;
    for (const auto& r : e.agents) {
      const double m = r.margin(c);
      const bool now = std::isfinite(m) && m < 0.0;
      bool& was = violated_[{static_cast<int>(c), r.id}];
      if (now == was) continue;
      was = now;
      const std::string what = std::string(monitor::to_string(c)) + " constraint";
      if (now)
        on_event(e.time_s, fx::LogLevel::kWarning,
                 what + " violated by agent " + std::to_string(r.id) + " (margin " + format_m(m) +
                     " m)");
      else
        on_event(e.time_s, fx::LogLevel::kInfo,
                 what + " holds again for agent " + std::to_string(r.id));
    }
  }
}

}  // namespace continuum::monitor
