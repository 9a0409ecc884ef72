#include "continuum/config.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <stdexcept>

#include "continuum/formation.hpp"
#include "continuum/safety.hpp"
#include "continuum/team.hpp"

namespace continuum {

namespace {

// A weight this far below zero is a follower outside its in-neighbour simplex;
// anything closer is a follower on an edge, computed with rounding error.
constexpr double kWeightTolerance = 1e-9;
// Agents closer than this are "at the same position" (m).
constexpr double kCoincidentTolerance_m = 1e-9;
// Positions are bounded so that products in the weight and affine solves stay
// far from overflow; 1000 km is far beyond any formation flight.
constexpr double kMaxCoordinate_m = 1e6;
// sigma_min(Q) / sigma_max(Q) below this is a singular waypoint.
constexpr double kSingularRatio = 1e-9;

std::string join_ids(const std::vector<int>& ids) {
  std::string s;
  for (int id : ids) s += (s.empty() ? "" : ", ") + std::to_string(id);
  return s;
}

std::string fmt(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

std::string fmt_vec(const Eigen::VectorXd& v) {
  std::string s = "[";
  for (Eigen::Index i = 0; i < v.size(); ++i) s += (i ? ", " : "") + fmt(v[i]);
  return s + "]";
}

const char* simplex_name(int n) { return n == 2 ? "triangle" : n == 3 ? "tetrahedron" : "simplex"; }

// yaml-cpp keeps repeated map keys and answers lookups with the first one, so a
// repeated key would silently lose a value: reject it everywhere.
void reject_duplicate_keys(const yaml::Node& n) {
  if (n.is_map()) {
    const auto keys = n.keys();
    const auto values = n.items();
    std::set<std::string> seen;
    for (std::size_t i = 0; i < keys.size(); ++i) {
      if (!seen.insert(keys[i]).second) values[i].fail("duplicate key '" + keys[i] + "'");
      reject_duplicate_keys(values[i]);
    }
  } else if (n.is_sequence()) {
    for (const auto& c : n.items()) reject_duplicate_keys(c);
  }
}

int parse_id_key(const yaml::Node& value, const std::string& key) {
  std::size_t used = 0;
  int id = 0;
  try {
    id = std::stoi(key, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != key.size()) value.fail("'" + key + "' is not an agent id");
  return id;
}

Eigen::VectorXd parse_position(const yaml::Node& n, int dim) {
  const auto v = n.as<std::vector<double>>();
  if (static_cast<int>(v.size()) != dim)
    n.fail("expected " + std::to_string(dim) + " coordinates (team.dimension), found " +
           std::to_string(v.size()));
  for (std::size_t i = 0; i < v.size(); ++i)
    if (std::abs(v[i]) > kMaxCoordinate_m)
      n.at(i).fail("coordinate " + fmt(v[i]) + " m is beyond +-" + fmt(kMaxCoordinate_m) +
                   " m, the range the formation mathematics is checked for");
  return Eigen::Map<const Eigen::VectorXd>(v.data(), dim);
}

double positive(const yaml::Node& n, const char* unit) {
  const double v = n.as<double>();
  if (!(v > 0.0)) n.fail("must be > 0 " + std::string(unit) + ", found " + fmt(v));
  return v;
}

double non_negative(const yaml::Node& n, const char* unit) {
  const double v = n.as<double>();
  if (v < 0.0) n.fail("must be >= 0 " + std::string(unit) + ", found " + fmt(v));
  return v;
}

// designed: a mission's team, whose delta the designer chooses.
TeamSpec parse_team(const yaml::Node& n, bool designed = false) {
  if (designed)
    n.allow_keys({"dimension", "epsilon", "altitude", "min_height", "follower_mode"});
  else
    n.allow_keys({"dimension", "epsilon", "delta", "delta_local", "altitude", "min_height",
                  "follower_mode"});
  TeamSpec t;
  const yaml::Node dim = n["dimension"];
  t.dimension = dim.as<int>();
  if (t.dimension != 2 && t.dimension != 3)
    dim.fail("must be 2 (planar team) or 3 (four leaders), found " + std::to_string(t.dimension));
  t.epsilon_m = positive(n["epsilon"], "m");
  if (!designed) t.delta_m = positive(n["delta"], "m");
  if (t.dimension == 2) {
    t.altitude_m = positive(n["altitude"], "m");
    if (auto h = n.optional("min_height"))
      h->fail(
          "applies to 3-D teams, whose heights come from the deformation; a planar team "
          "flies at team.altitude");
  } else {
    if (auto a = n.optional("altitude"))
      a->fail(
          "a 3-D team takes every vehicle's height from the deformation (its positions' z); "
          "give team.min_height, the ground clearance the plan must keep, instead");
    t.altitude_m = 0.0;
    if (auto h = n.optional("min_height")) t.min_height_m = non_negative(*h, "m");
  }
  if (auto m = n.optional("follower_mode")) {
    const auto s = m->as<std::string>();
    if (s == "global")
      t.follower_mode = FollowerMode::kGlobal;
    else if (s == "local")
      t.follower_mode = FollowerMode::kLocal;
    else
      m->fail("expected 'global' or 'local', found '" + s + "'");
  }
  if (auto l = n.optional("delta_local")) {
    if (t.follower_mode != FollowerMode::kLocal)
      l->fail(
          "applies to follower_mode local only: a global follower's local desired position is "
          "its global one, so team.delta bounds both");
    t.delta_local_m = positive(*l, "m");
  }
  return t;
}

// Agents and where each came from, so later checks can point at the file.
struct AgentNodes {
  std::vector<yaml::Node> agent, position;
  std::vector<std::optional<yaml::Node>> neighbors;
};

std::vector<AgentSpec> parse_agents(const yaml::Node& list, int dim, AgentNodes& where) {
  list.expect_sequence();
  if (list.size() == 0) list.fail("a team needs at least one agent");
  std::vector<AgentSpec> agents;
  std::map<int, std::size_t> index;
  for (const yaml::Node& a : list.items()) {
    a.expect_map();
    a.allow_keys({"id", "role", "position", "neighbors"});
    AgentSpec s;
    const yaml::Node id = a["id"];
    s.id = id.as<int>();
    if (s.id < 1) id.fail("agent ids are integers >= 1, found " + std::to_string(s.id));
    if (index.count(s.id))
      id.fail("duplicate agent id " + std::to_string(s.id) + " (first at " +
              where.agent[index[s.id]].where() + ")");
    const yaml::Node role = a["role"];
    const auto r = role.as<std::string>();
    if (r == "leader")
      s.role = Role::kLeader;
    else if (r == "follower")
      s.role = Role::kFollower;
    else
      role.fail("expected 'leader' or 'follower', found '" + r + "'");
    const yaml::Node pos = a["position"];
    s.position_m = parse_position(pos, dim);
    auto nb = a.optional("neighbors");
    if (s.role == Role::kLeader) {
      if (nb && !(nb->is_sequence() && nb->size() == 0))
        nb->fail("leader " + std::to_string(s.id) +
                 " takes no in-neighbours (leaders fly the plan; only followers have neighbors)");
    } else {
      if (!nb) a.fail("follower " + std::to_string(s.id) + ": missing key 'neighbors'");
      nb->expect_sequence();
      if (static_cast<int>(nb->size()) != dim + 1)
        nb->fail("follower " + std::to_string(s.id) + " needs exactly " + std::to_string(dim + 1) +
                 " in-neighbour ids (team.dimension + 1), found " + std::to_string(nb->size()));
      for (const yaml::Node& e : nb->items()) {
        const int j = e.as<int>();
        if (j == s.id) e.fail("follower " + std::to_string(s.id) + " lists itself as in-neighbour");
        if (std::find(s.neighbors.begin(), s.neighbors.end(), j) != s.neighbors.end())
          e.fail("follower " + std::to_string(s.id) + " lists in-neighbour " + std::to_string(j) +
                 " twice");
        s.neighbors.push_back(j);
      }
    }
    index[s.id] = agents.size();
    agents.push_back(std::move(s));
    where.agent.push_back(a);
    where.position.push_back(pos);
    where.neighbors.push_back(nb);
  }
  // Neighbour ids may refer to agents listed later, so resolve them afterwards.
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const auto& s = agents[i];
    for (std::size_t k = 0; k < s.neighbors.size(); ++k)
      if (!index.count(s.neighbors[k]))
        where.neighbors[i]->at(k).fail("follower " + std::to_string(s.id) + ": in-neighbour " +
                                       std::to_string(s.neighbors[k]) +
                                       " is not an agent of this team");
  }
  return agents;
}

bool single_vehicle(const std::vector<AgentSpec>& agents) {
  return agents.size() == 1 && agents[0].role == Role::kLeader;
}

// Parsing has checked ids, roles and neighbour lists; Formation checks the
// geometry. What stays here is what the flight needs beyond a Formation: every
// follower driven by the leaders, no two agents in one place, every follower
// inside the leading simplex and inside its in-neighbours' simplex.
void validate_formation(int dim, const std::vector<AgentSpec>& agents, const AgentNodes& where,
                        const yaml::Node& list) {
  std::vector<int> leaders;
  std::map<int, std::size_t> index;
  for (std::size_t i = 0; i < agents.size(); ++i) {
    index[agents[i].id] = i;
    if (agents[i].role == Role::kLeader) leaders.push_back(agents[i].id);
  }
  if (single_vehicle(agents)) return;

  // Every follower must reach a leader through its in-neighbours; a group of
  // followers that only listen to each other makes I - W_b singular.
  std::set<int> driven(leaders.begin(), leaders.end());
  for (bool grew = true; grew;) {
    grew = false;
    for (const auto& a : agents)
      if (!driven.count(a.id))
        for (int j : a.neighbors)
          if (driven.count(j)) {
            driven.insert(a.id);
            grew = true;
            break;
          }
  }
  std::vector<int> undriven;
  for (const auto& a : agents)
    if (!driven.count(a.id)) undriven.push_back(a.id);
  if (!undriven.empty() && static_cast<int>(leaders.size()) == dim + 1)
    where.neighbors[index[undriven.front()]]->fail(
        "followers " + join_ids(undriven) +
        " are not driven by the leaders: no chain of in-neighbours reaches a leader, so I - W_b is "
        "singular");

  for (std::size_t i = 0; i < agents.size(); ++i)
    for (std::size_t j = i + 1; j < agents.size(); ++j)
      if ((agents[i].position_m - agents[j].position_m).norm() < kCoincidentTolerance_m)
        where.position[j].fail("agent " + std::to_string(agents[j].id) +
                               " is at the same position as agent " + std::to_string(agents[i].id));

  std::optional<Formation> formation;
  try {
    formation.emplace(dim, agents);
  } catch (const FormationError& e) {
    switch (e.kind()) {
      case FormationError::Kind::kLeaderCount:
        list.fail("a " + std::to_string(dim) + "-D team needs exactly " + std::to_string(dim + 1) +
                  " leaders, found " + std::to_string(leaders.size()) +
                  (leaders.empty() ? std::string() : " (" + join_ids(leaders) + ")") +
                  "; only a single-vehicle team (one leader, no followers) may have fewer");
      case FormationError::Kind::kDegenerateLeaders:
        list.fail("leaders " + join_ids(leaders) + " are degenerate (" +
                  (dim == 2 ? "collinear" : "coplanar") + "): they span no leading " +
                  simplex_name(dim));
      case FormationError::Kind::kDegenerateNeighbours: {
        const AgentSpec& f = agents[index.at(e.agent_id())];
        where.neighbors[index.at(f.id)]->fail(
            "in-neighbours " + join_ids(f.neighbors) + " of follower " + std::to_string(f.id) +
            " are degenerate (" + (dim == 2 ? "collinear" : "coplanar") + "): they span no " +
            simplex_name(dim));
      }
      default:
        list.fail(e.what());
    }
  }

  const Eigen::MatrixXd& P0 = formation->leading_simplex_reference();
  for (std::size_t i = 0; i < agents.size(); ++i) {
    const auto& f = agents[i];
    if (f.role != Role::kFollower) continue;
    const double d = signed_distance_to_simplex(P0, f.position_m);
    if (!(d > 0.0))
      where.position[i].fail("follower " + std::to_string(f.id) + " at " + fmt_vec(f.position_m) +
                             " is not inside the leading " + simplex_name(dim) + " of leaders " +
                             join_ids(leaders) + " (signed distance " + fmt(d) + " m)");
    const std::map<int, double>& w = formation->weights().at(f.id);
    for (int j : f.neighbors)
      if (w.at(j) < -kWeightTolerance)
        where.position[i].fail("follower " + std::to_string(f.id) + " is outside the " +
                               simplex_name(dim) + " of its in-neighbours " +
                               join_ids(f.neighbors) + ": weight w_" + std::to_string(f.id) + "," +
                               std::to_string(j) + " = " + fmt(w.at(j)) + " < 0");
  }
}

// Q = R(rotate) * H(shear) * S(scale): scale first, then shear, then rotate.
// In 3-D the shear is x += k y as in 2-D, and `rotate` turns about the
// vertical axis (a number) or about any axis ({axis: [x, y, z], angle: deg}).
Eigen::MatrixXd transform_matrix(const yaml::Node& wp, int dim) {
  Eigen::MatrixXd S = Eigen::MatrixXd::Identity(dim, dim);
  if (auto s = wp.optional("scale")) {
    if (s->is_sequence()) {
      const auto v = s->as<std::vector<double>>();
      if (static_cast<int>(v.size()) != dim)
        s->fail("per-axis scale needs " + std::to_string(dim) + " entries " +
                (dim == 2 ? "[sx, sy]" : "[sx, sy, sz]") + ", found " + std::to_string(v.size()));
      for (int k = 0; k < dim; ++k) S(k, k) = v[static_cast<std::size_t>(k)];
    } else {
      S *= s->as<double>();
    }
  }
  Eigen::MatrixXd H = Eigen::MatrixXd::Identity(dim, dim);
  if (auto h = wp.optional("shear")) H(0, 1) = h->as<double>();
  Eigen::MatrixXd R = Eigen::MatrixXd::Identity(dim, dim);
  if (auto r = wp.optional("rotate")) {
    Eigen::Vector3d axis = Eigen::Vector3d::UnitZ();
    double deg = 0.0;
    if (r->is_map()) {
      if (dim != 3)
        r->fail("a rotation about an axis needs a 3-D team; in 2-D 'rotate' is an angle (degrees)");
      r->allow_keys({"axis", "angle"});
      const yaml::Node an = (*r)["axis"];
      const auto v = an.as<std::vector<double>>();
      if (v.size() != 3)
        an.fail("expected 3 components [x, y, z], found " + std::to_string(v.size()));
      axis = Eigen::Vector3d(v[0], v[1], v[2]);
      if (!(axis.norm() > 1e-12) || !axis.allFinite())
        an.fail("the rotation axis must not be zero");
      deg = (*r)["angle"].as<double>();
    } else {
      deg = r->as<double>();
    }
    const double a = deg * std::numbers::pi / 180.0;
    if (dim == 2)
      R << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
    else
      R = Eigen::AngleAxisd(a, axis.normalized()).toRotationMatrix();
  }
  return R * H * S;
}

// cfg: the team and agents, parsed and checked.
PlanSpec parse_plan(const yaml::Node& n, const TeamConfig& cfg) {
  n.allow_keys({"segment_duration", "v_max", "waypoints"});
  PlanSpec p;
  if (auto d = n.optional("segment_duration")) p.segment_duration_s = positive(*d, "s");
  if (auto v = n.optional("v_max")) p.v_max_m_s = non_negative(*v, "m/s");

  const int dim = cfg.team.dimension;
  const bool single = cfg.single_vehicle();
  const std::vector<int> leaders = cfg.leader_ids();
  const Eigen::MatrixXd P0 = cfg.leader_reference();
  std::map<int, Eigen::VectorXd> ref;
  for (std::size_t k = 0; k < leaders.size(); ++k)
    ref[leaders[k]] = P0.row(static_cast<Eigen::Index>(k)).transpose();
  const Eigen::VectorXd centroid = P0.colwise().mean().transpose();

  const yaml::Node list = n["waypoints"];
  list.expect_sequence();
  if (list.size() == 0) list.fail("a plan needs at least one waypoint (where the flight starts)");
  std::size_t index = 0;
  for (const yaml::Node& wn : list.items()) {
    wn.expect_map();
    wn.allow_keys({"leaders", "scale", "rotate", "shear", "translate", "duration", "hold"});
    PlanWaypoint wp;
    const bool explicit_leaders = wn.has("leaders");
    const bool transform =
        wn.has("scale") || wn.has("rotate") || wn.has("shear") || wn.has("translate");
    if (explicit_leaders == transform)
      wn.fail(
          explicit_leaders
              ? "give either 'leaders' or a transform (scale, rotate, shear, translate), not both"
              : "needs 'leaders' or at least one of scale, rotate, shear, translate");
    if (explicit_leaders) {
      const yaml::Node ln = wn["leaders"];
      ln.expect_map();
      const auto keys = ln.keys();
      const auto values = ln.items();
      for (std::size_t k = 0; k < keys.size(); ++k) {
        const int id = parse_id_key(values[k], keys[k]);
        if (!ref.count(id))
          values[k].fail("agent " + std::to_string(id) +
                         " is not a leader of this team (leaders: " + join_ids(leaders) + ")");
        wp.leaders[id] = parse_position(values[k], dim);
      }
      for (int id : leaders)
        if (!wp.leaders.count(id))
          ln.fail("missing leader " + std::to_string(id) +
                  " (a waypoint places every leader: " + join_ids(leaders) + ")");
    } else {
      if (single)
        wn.fail(
            "a single-vehicle team has no leading triangle to transform; give explicit "
            "'leaders: {" +
            std::to_string(leaders[0]) + ": [...]}' positions");
      const Eigen::MatrixXd Q = transform_matrix(wn, dim);
      Eigen::VectorXd t = Eigen::VectorXd::Zero(dim);
      if (auto tn = wn.optional("translate")) t = parse_position(*tn, dim);
      for (int id : leaders) {
        wp.leaders[id] = centroid + t + Q * (ref[id] - centroid);
        if (!(wp.leaders[id].cwiseAbs().maxCoeff() <= kMaxCoordinate_m))
          wn.fail("this transform puts leader " + std::to_string(id) + " at " +
                  fmt_vec(wp.leaders[id]) + ", beyond +-" + fmt(kMaxCoordinate_m) + " m");
      }
    }

    if (!single) {
      Eigen::MatrixXd P(leaders.size(), dim);
      for (std::size_t k = 0; k < leaders.size(); ++k)
        P.row(k) = wp.leaders[leaders[k]].transpose();
      const Eigen::MatrixXd Q = affine_from_leaders(P0, P).Q;
      const Eigen::VectorXd sv = singular_values(Q);
      const double det = Q.determinant();
      if (sv[sv.size() - 1] <= kSingularRatio * sv[0])
        wn.fail("this waypoint makes Q singular (singular values " + fmt_vec(sv) +
                "): the leaders collapse onto a line");
      if (det <= 0.0)
        wn.fail("this waypoint reflects the formation (det Q = " + fmt(det) +
                " <= 0); continuum deformation needs det Q > 0");
    }

    if (auto d = wn.optional("duration")) {
      if (index == 0)
        d->fail(
            "the first waypoint is where the flight starts: no segment ends here, so it takes "
            "no 'duration'");
      wp.duration_s = positive(*d, "s");
    } else if (index > 0) {
      wp.duration_s = p.segment_duration_s;
    }
    if (auto h = wn.optional("hold")) wp.hold_s = non_negative(*h, "s");
    p.waypoints.push_back(std::move(wp));
    ++index;
  }
  return p;
}

// 3-D: heights come from the deformation, so the plan itself must keep every
// vehicle clear of the ground and the take-off columns apart.
void check_heights(const TeamConfig& cfg, const yaml::Node& plan) {
  const double grown = cfg.team.epsilon_m + cfg.team.delta_m;
  const LowestBall low = lowest_ball(cfg);
  if (low.height_m < cfg.team.min_height_m)
    plan["waypoints"]
        .at(static_cast<std::size_t>(low.waypoint))
        .fail("this waypoint takes agent " + std::to_string(low.agent) + " to a height where its " +
              "ball grown by delta reaches down to " + fmt(low.height_m) +
              " m, below team.min_height " + fmt(cfg.team.min_height_m) + " m");
  const GroundGap gap = closest_on_ground(cfg);
  if (gap.distance_m < 2.0 * grown)
    plan["waypoints"].at(0).fail("agents " + std::to_string(gap.a) + " and " +
                                 std::to_string(gap.b) + " stand " + fmt(gap.distance_m) +
                                 " m apart on the ground below their start positions, less than " +
                                 "2 (epsilon + delta) = " + fmt(2.0 * grown) +
                                 " m: they take off vertically from there and could collide");
}

void emit_canonical(YAML::Emitter& e, const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Map: {
      // Sort (key, index) pairs, never the nodes: assigning a YAML::Node
      // overwrites the node it refers to, so moving nodes would edit the document.
      std::vector<YAML::Node> values;
      std::vector<std::pair<std::string, std::size_t>> order;
      for (const auto& it : n) {
        std::string key;
        if (it.first.IsScalar()) {
          key = it.first.Scalar();
        } else {
          YAML::Emitter k;
          emit_canonical(k, it.first);
          key = k.c_str();
        }
        order.emplace_back(std::move(key), values.size());
        values.push_back(it.second);
      }
      std::stable_sort(order.begin(), order.end());
      e << YAML::BeginMap;
      for (const auto& [k, i] : order) {
        e << YAML::Key << YAML::DoubleQuoted << k << YAML::Value;
        emit_canonical(e, values[i]);
      }
      e << YAML::EndMap;
      break;
    }
    case YAML::NodeType::Sequence:
      e << YAML::BeginSeq;
      for (const auto& c : n) emit_canonical(e, c);
      e << YAML::EndSeq;
      break;
    case YAML::NodeType::Scalar:
      e << YAML::DoubleQuoted << n.Scalar();
      break;
    default:
      e << YAML::Null;
      break;
  }
}

bool known_agent(const std::vector<AgentSpec>& agents, int id) {
  return std::any_of(agents.begin(), agents.end(), [id](const AgentSpec& a) { return a.id == id; });
}

// A PX4 topic namespace is one ROS 2 name segment: it is spliced into
// rt/<ns>/fmu/... as it is.
bool valid_px4_namespace(const std::string& ns) {
  if (ns.empty() || !(std::isalpha(static_cast<unsigned char>(ns[0])) || ns[0] == '_'))
    return false;
  return std::all_of(ns.begin(), ns.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
  });
}

Px4Params parse_px4(const yaml::Node& n, const std::vector<AgentSpec>& agents) {
  n.expect_map();
  n.allow_keys({"messages", "stream_before_offboard", "ack_timeout", "command_attempts",
                "odometry_timeout", "agents", "deny_arming", "leave_offboard"});
  Px4Params p;
  if (auto c = n.optional("messages")) {
    const std::string v = c->as<std::string>();
    if (v == "v1.14")
      p.messages = Px4Messages::kV1_14;
    else if (v == "v1.15")
      p.messages = Px4Messages::kV1_15;
    else if (v == "v1.16")
      p.messages = Px4Messages::kV1_16;
    else
      c->fail("expected v1.14, v1.15 or v1.16, found " + v);
  }
  auto time_s = [](const yaml::Node& c) {
    const double v = c.as<double>();
    if (!std::isfinite(v) || v <= 0.0 || v > 60.0)
      c.fail("must be a time in (0, 60] s, found " + c.raw().Scalar());
    return v;
  };
  if (auto c = n.optional("stream_before_offboard")) p.stream_before_offboard_s = time_s(*c);
  if (auto c = n.optional("ack_timeout")) p.ack_timeout_s = time_s(*c);
  if (auto c = n.optional("odometry_timeout")) p.odometry_timeout_s = time_s(*c);
  if (auto c = n.optional("command_attempts")) {
    p.command_attempts = c->as<int>();
    if (p.command_attempts < 1 || p.command_attempts > 100)
      c->fail("must be an integer in [1, 100], found " + c->raw().Scalar());
  }
  auto agent_id = [&](const yaml::Node& c) {
    const int id = c.as<int>();
    if (!known_agent(agents, id)) c.fail("no agent with id " + std::to_string(id));
    return id;
  };
  if (auto c = n.optional("agents"); c && !c->raw().IsNull()) {
    c->expect_map();
    for (const std::string& key : c->keys()) {
      const yaml::Node e = (*c)[key];
      int id = 0;
      try {
        id = std::stoi(key);
      } catch (const std::exception&) {
        e.fail("expected an agent id, found '" + key + "'");
      }
      if (!known_agent(agents, id)) e.fail("no agent with id " + key);
      e.expect_map();
      e.allow_keys({"instance", "namespace"});
      Px4Vehicle v;
      v.instance = e.required<int>("instance");
      if (v.instance < 0 || v.instance > 253)
        e["instance"].fail("a PX4 instance is in [0, 253] (MAV_SYS_ID = instance + 1)");
      v.ns = v.instance == 0 ? "" : "px4_" + std::to_string(v.instance);
      if (auto ns = e.optional("namespace")) {
        v.ns = ns->as<std::string>();
        if (!v.ns.empty() && !valid_px4_namespace(v.ns))
          ns->fail("a namespace is letters, digits and _, not starting with a digit");
      }
      p.agents[id] = v;
    }
  }
  if (auto c = n.optional("deny_arming"); c && !c->raw().IsNull()) {
    c->expect_sequence();
    for (const yaml::Node& e : c->items()) p.deny_arming.push_back(agent_id(e));
  }
  if (auto c = n.optional("leave_offboard"); c && !c->raw().IsNull()) {
    c->expect_map();
    c->allow_keys({"agent", "at"});
    p.leave_offboard_agent = agent_id((*c)["agent"]);
    p.leave_offboard_at_s = (*c)["at"].as<double>();
    if (!std::isfinite(p.leave_offboard_at_s) || p.leave_offboard_at_s < 0.0)
      (*c)["at"].fail("must be a simulated time >= 0 s");
  }
  return p;
}

VehicleInterfaceParams parse_vehicle_interface(const yaml::Node& n,
                                               const std::vector<AgentSpec>& agents) {
  n.expect_map();
  n.allow_keys({"interface", "setpoint_timeout", "setpoint_loss_hold", "command_timeout", "px4"});
  VehicleInterfaceParams p;
  if (auto c = n.optional("interface")) {
    const std::string v = c->as<std::string>();
    if (v == "motors")
      p.interface = VehicleInterface::kMotors;
    else if (v == "setpoint")
      p.interface = VehicleInterface::kSetpoint;
    else if (v == "px4")
      p.interface = VehicleInterface::kPx4;
    else
      c->fail("expected motors, setpoint or px4, found " + v);
  }
  auto positive_s = [](const yaml::Node& c) {
    const double v = c.as<double>();
    if (!std::isfinite(v) || v <= 0.0 || v > 60.0)
      c.fail("must be a time in (0, 60] s, found " + c.raw().Scalar());
    return v;
  };
  if (auto c = n.optional("setpoint_timeout")) p.setpoint_timeout_s = positive_s(*c);
  if (auto c = n.optional("setpoint_loss_hold")) p.setpoint_loss_hold_s = positive_s(*c);
  if (auto c = n.optional("command_timeout")) p.command_timeout_s = positive_s(*c);
  if (auto c = n.optional("px4"); c && !c->raw().IsNull()) p.px4 = parse_px4(*c, agents);
  return p;
}

// Two PX4 vehicles on one topic namespace would read each other's commands.
void check_px4_vehicles(const TeamConfig& cfg, const yaml::Node& root) {
  std::map<std::string, int> ns;
  std::map<int, int> instance;
  for (const AgentSpec& a : cfg.agents) {
    const Px4Vehicle v = cfg.px4_vehicle(a.id);
    if (auto [it, fresh] = ns.emplace(v.ns, a.id); !fresh)
      root.fail("vehicle.px4: agents " + std::to_string(it->second) + " and " +
                std::to_string(a.id) + " share the PX4 topic namespace '" + v.ns + "'");
    if (auto [it, fresh] = instance.emplace(v.instance, a.id); !fresh)
      root.fail("vehicle.px4: agents " + std::to_string(it->second) + " and " +
                std::to_string(a.id) + " share PX4 instance " + std::to_string(v.instance) +
                " (MAV_SYS_ID " + std::to_string(v.system_id()) + ")");
  }
}

SecurityParams parse_security(const yaml::Node& n) {
  n.expect_map();
  n.allow_keys({"enabled", "pki", "protection", "domains", "validity_days", "organization",
                "renew_after", "max_renewals"});
  SecurityParams p;
  p.enabled = n.get<bool>("enabled", p.enabled);
  p.pki = n.get<std::string>("pki", p.pki);
  if (auto c = n.optional("protection")) {
    const std::string v = c->as<std::string>();
    if (v == "encrypt")
      p.protection = Protection::kEncrypt;
    else if (v == "sign")
      p.protection = Protection::kSign;
    else
      c->fail("expected encrypt or sign, found " + v);
  }
  if (auto c = n.optional("domains")) {
    c->expect_sequence();
    if (c->size() != 2) c->fail("expected [min, max]");
    p.domain_min = c->at(0).as<int>();
    p.domain_max = c->at(1).as<int>();
    if (p.domain_min < 0 || p.domain_max > 232 || p.domain_min > p.domain_max)
      c->fail("expected 0 <= min <= max <= 232, found [" + std::to_string(p.domain_min) + ", " +
              std::to_string(p.domain_max) + "]");
  }
  if (auto c = n.optional("renew_after")) {
    p.renew_after_s = c->as<double>();
    if (!(p.renew_after_s >= 0.0) || p.renew_after_s > 3600.0)
      c->fail("must be a number of seconds in [0, 3600] (0: never), found " + c->raw().Scalar());
  }
  if (auto c = n.optional("max_renewals")) {
    p.max_renewals = c->as<int>();
    if (p.max_renewals < 0 || p.max_renewals > 100)
      c->fail("must be an integer in [0, 100], found " + c->raw().Scalar());
  }
  if (auto c = n.optional("validity_days")) {
    p.validity_days = c->as<double>();
    if (!(p.validity_days > 0.0) || p.validity_days > 36500.0)
      c->fail("must be a number of days in (0, 36500], found " + c->raw().Scalar());
  }
  if (auto c = n.optional("organization")) {
    p.organization = c->as<std::string>();
    // One plain RDN value: no character RFC 2253 would have to escape.
    if (p.organization.empty() || p.organization.find_first_of(",+\"<>;=\\#/") != std::string::npos)
      c->fail("must be a non-empty name without , + \" < > ; = \\ # /");
  }
  return p;
}

}  // namespace

const char* to_string(Protection p) { return p == Protection::kSign ? "sign" : "encrypt"; }

const char* to_string(VehicleInterface v) {
  switch (v) {
    case VehicleInterface::kSetpoint:
      return "setpoint";
    case VehicleInterface::kPx4:
      return "px4";
    case VehicleInterface::kMotors:
      break;
  }
  return "motors";
}

const char* to_string(Px4Messages m) {
  switch (m) {
    case Px4Messages::kV1_14:
      return "v1.14";
    case Px4Messages::kV1_16:
      return "v1.16";
    case Px4Messages::kV1_15:
      break;
  }
  return "v1.15";
}

Px4Vehicle TeamConfig::px4_vehicle(int id) const {
  if (auto it = vehicle.px4.agents.find(id); it != vehicle.px4.agents.end()) return it->second;
  Px4Vehicle v;
  for (std::size_t i = 0; i < agents.size(); ++i)
    if (agents[i].id == id) v.instance = static_cast<int>(i);
  v.ns = v.instance == 0 ? "" : "px4_" + std::to_string(v.instance);
  return v;
}

const AgentSpec& TeamConfig::agent(int id) const {
  for (const auto& a : agents)
    if (a.id == id) return a;
  throw std::out_of_range("no agent with id " + std::to_string(id));
}

std::vector<int> TeamConfig::leader_ids() const {
  std::vector<int> ids;
  for (const auto& a : agents)
    if (a.role == Role::kLeader) ids.push_back(a.id);
  return ids;
}

std::vector<int> TeamConfig::follower_ids() const {
  std::vector<int> ids;
  for (const auto& a : agents)
    if (a.role == Role::kFollower) ids.push_back(a.id);
  return ids;
}

Eigen::MatrixXd TeamConfig::leader_reference() const {
  const std::vector<int> ids = leader_ids();
  Eigen::MatrixXd P0(static_cast<Eigen::Index>(ids.size()), team.dimension);
  for (std::size_t k = 0; k < ids.size(); ++k) {
    const Eigen::VectorXd& p = agent(ids[k]).position_m;
    if (p.size() != team.dimension)
      throw std::invalid_argument("agent " + std::to_string(ids[k]) +
                                  ": position has the wrong size");
    P0.row(static_cast<Eigen::Index>(k)) = p.transpose();
  }
  return P0;
}

bool TeamConfig::single_vehicle() const { return continuum::single_vehicle(agents); }

std::string canonical_yaml(const yaml::Node& root) {
  YAML::Emitter e;
  emit_canonical(e, root.raw());
  return e.c_str();
}

std::uint64_t fnv1a64(std::string_view bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

std::string fingerprint_hex(std::uint64_t fingerprint) {
  char buf[19];
  std::snprintf(buf, sizeof buf, "0x%016llx", static_cast<unsigned long long>(fingerprint));
  return buf;
}

namespace {
// The config format this build reads: a config's optional top-level `schema`
// (default 1) may not exceed it (docs/config.md). Raised with every change that
// an older build would misread or reject.
constexpr int kConfigSchema = 1;

// Everything but the plan; `designed`: a mission's team (no delta, no plan).
TeamConfig parse_sections(const yaml::Node& root, bool designed) {
  root.expect_map();
  reject_duplicate_keys(root);
  // Before the keys: a newer config may have keys this build does not know,
  // and "too new" is the message its user needs.
  if (auto v = root.optional("schema")) {
    const int schema = v->as<int>();
    if (schema < 1) v->fail("schema " + std::to_string(schema) + ": the config schemas start at 1");
    if (schema > kConfigSchema)
      v->fail("config schema " + std::to_string(schema) +
              " is newer than this build of "
              "Continuum reads (schema " +
              std::to_string(kConfigSchema) +
              "): use a build or image made from newer sources (docs/config.md)");
  }
  if (designed)
    root.allow_keys({"schema", "team", "agents", "simulation", "control", "faults", "security",
                     "obstacles", "guard", "vehicle", "mission"});
  else
    root.allow_keys({"schema", "team", "agents", "plan", "simulation", "control", "faults",
                     "security", "obstacles", "guard", "vehicle"});
  TeamConfig cfg;
  cfg.file = root.source().file;
  cfg.team = parse_team(root["team"], designed);
  AgentNodes where;
  const yaml::Node agents = root["agents"];
  cfg.agents = parse_agents(agents, cfg.team.dimension, where);
  validate_formation(cfg.team.dimension, cfg.agents, where, agents);
  if (!designed) cfg.plan = parse_plan(root["plan"], cfg);
  if (!designed && cfg.team.dimension == 3 && !cfg.single_vehicle())
    check_heights(cfg, root["plan"]);
  if (auto o = root.optional("obstacles"); o && !o->raw().IsNull())
    cfg.obstacles = parse_obstacles(*o, cfg.team.dimension);
  if (auto g = root.optional("guard"); g && !g->raw().IsNull()) {
    g->allow_keys({"enabled", "margin"});
    if (auto e = g->optional("enabled")) cfg.guard.enabled = e->as<bool>();
    if (auto m = g->optional("margin")) cfg.guard.margin_m = non_negative(*m, "m");
  }
  // An empty section (`simulation:`) means "all defaults", like an absent one.
  if (auto s = root.optional("simulation"); s && !s->raw().IsNull())
    cfg.sim = parse_simulation_params(*s);
  if (auto c = root.optional("control"); c && !c->raw().IsNull())
    cfg.control = parse_control_params(*c);
  if (auto f = root.optional("faults"); f && !f->raw().IsNull())
    cfg.faults = parse_fault_params(*f);
  if (auto s = root.optional("security"); s && !s->raw().IsNull())
    cfg.security = parse_security(*s);
  if (auto v = root.optional("vehicle"); v && !v->raw().IsNull())
    cfg.vehicle = parse_vehicle_interface(*v, cfg.agents);
  if (cfg.vehicle.interface == VehicleInterface::kPx4) check_px4_vehicles(cfg, root);
  cfg.fingerprint = fnv1a64(canonical_yaml(root));
  return cfg;
}

}  // namespace

std::vector<Obstacle> parse_obstacles(const yaml::Node& list, int dim) {
  list.expect_sequence();
  std::vector<Obstacle> out;
  for (const yaml::Node& on : list.items()) {
    on.expect_map();
    on.allow_keys({"name", "polygon", "box"});
    Obstacle o;
    o.name = on.get<std::string>("name", "obstacle " + std::to_string(out.size()));
    if (on.has("polygon") == on.has("box")) on.fail("give exactly one of 'polygon' or 'box'");
    try {
      if (auto p = on.optional("polygon")) {
        if (dim != 2) p->fail("polygons are 2-D obstacles; a 3-D team uses 'box'");
        p->expect_sequence();
        Eigen::MatrixXd V(static_cast<Eigen::Index>(p->size()), 2);
        Eigen::Index r = 0;
        for (const yaml::Node& v : p->items()) V.row(r++) = parse_position(v, 2).transpose();
        o.shape = convex_polygon(V);
      } else {
        const yaml::Node b = on["box"];
        b.expect_map();
        b.allow_keys({"min", "max"});
        o.shape = box(parse_position(b["min"], dim), parse_position(b["max"], dim));
      }
    } catch (const std::invalid_argument& e) {
      on.fail(e.what());
    }
    out.push_back(std::move(o));
  }
  return out;
}

TeamConfig parse_mission_team(const yaml::Node& root) { return parse_sections(root, true); }

TeamConfig parse_team_config(const yaml::Node& root) { return parse_sections(root, false); }

TeamConfig load_team_config(const std::string& file, const std::vector<std::string>& overrides) {
  return parse_team_config(yaml::load_file(file, overrides));
}

}  // namespace continuum
