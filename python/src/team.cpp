// continuum.Team, check(), generate() and design(): core's config loader,
// team generator and designer and the plan tool's check (plan_check.hpp).
#include "team.hpp"

#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>
#include <yaml-cpp/yaml.h>

#include <fstream>
#include <sstream>

#include "common.hpp"
#include "continuum/designer.hpp"
#include "continuum/formation.hpp"
#include "continuum/mission.hpp"
#include "continuum/team_generator.hpp"
#include "continuum/trajectory.hpp"
#include "continuum/yaml_node.hpp"
#include "plan_check.hpp"

namespace continuum::py {

namespace {

using pyb::arg;
namespace tg = teamgen;

// An override value as --set takes it: strings as they are, everything else
// as JSON (which is YAML: numbers, booleans, lists).
std::string set_value(const pyb::handle& v) {
  if (pyb::isinstance<pyb::str>(v)) return v.cast<std::string>();
  if (pyb::isinstance<pyb::bool_>(v)) return v.cast<bool>() ? "true" : "false";
  return pyb::module_::import("json").attr("dumps")(v).cast<std::string>();
}

// {"team.delta": 0.3} or ["team.delta=0.3"] as --set arguments.
std::vector<std::string> overrides(const pyb::object& o) {
  std::vector<std::string> out;
  if (o.is_none()) return out;
  if (pyb::isinstance<pyb::dict>(o)) {
    for (const auto& [k, v] : o.cast<pyb::dict>())
      out.push_back(pyb::str(k).cast<std::string>() + "=" + set_value(v));
    return out;
  }
  if (pyb::isinstance<pyb::str>(o)) return {o.cast<std::string>()};
  for (const auto& s : o) out.push_back(pyb::str(s).cast<std::string>());
  return out;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void write_text(const std::string& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  out.close();
  if (!out) raise_error("ContinuumError", "cannot write " + path);
}

// The team's YAML as the tools see it after the overrides.
std::string team_yaml(const Team& t) {
  if (t.sets.empty()) return read_text(t.path);
  try {
    const yaml::Node root = yaml::load_file(t.path, t.sets);
    YAML::Emitter e;
    e << root.raw();
    std::string head = "# " + t.path + " with";
    for (const auto& s : t.sets) head += " --set " + s;
    return head + "\n" + e.c_str() + "\n";
  } catch (const yaml::ConfigError& e) {
    raise_error("ConfigError", e.what());
  }
}

const char* role_name(Role r) { return r == Role::kLeader ? "leader" : "follower"; }
const char* mode_name(FollowerMode m) { return m == FollowerMode::kLocal ? "local" : "global"; }

pyb::array_t<long> ids_array(const std::vector<int>& ids) {
  pyb::array_t<long> a(static_cast<pyb::ssize_t>(ids.size()));
  auto v = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < ids.size(); ++i) v(static_cast<pyb::ssize_t>(i)) = ids[i];
  return a;
}

std::size_t index_of(const TeamConfig& c, int id) {
  for (std::size_t i = 0; i < c.agents.size(); ++i)
    if (c.agents[i].id == id) return i;
  return c.agents.size();
}

pyb::array_t<double> positions(const TeamConfig& c) {
  const auto n = static_cast<pyb::ssize_t>(c.agents.size());
  const auto d = static_cast<pyb::ssize_t>(c.team.dimension);
  pyb::array_t<double> a({n, d});
  auto v = a.mutable_unchecked<2>();
  for (pyb::ssize_t i = 0; i < n; ++i)
    for (pyb::ssize_t k = 0; k < d; ++k)
      v(i, k) = c.agents[static_cast<std::size_t>(i)].position_m(k);
  return a;
}

// W[i, j] = w_ij in agent order: the follower's weight of in-neighbour j.
pyb::array_t<double> weights(const TeamConfig& c) {
  const auto n = static_cast<pyb::ssize_t>(c.agents.size());
  pyb::array_t<double> a({n, n});
  auto v = a.mutable_unchecked<2>();
  for (pyb::ssize_t i = 0; i < n; ++i)
    for (pyb::ssize_t j = 0; j < n; ++j) v(i, j) = 0.0;
  if (c.single_vehicle()) return a;
  const Formation f(c);
  for (const auto& [fid, row] : f.weights())
    for (const auto& [nid, w] : row)
      v(static_cast<pyb::ssize_t>(index_of(c, fid)), static_cast<pyb::ssize_t>(index_of(c, nid))) =
          w;
  return a;
}

pyb::array_t<bool> adjacency(const TeamConfig& c) {
  const auto n = static_cast<pyb::ssize_t>(c.agents.size());
  pyb::array_t<bool> a({n, n});
  auto v = a.mutable_unchecked<2>();
  for (pyb::ssize_t i = 0; i < n; ++i)
    for (pyb::ssize_t j = 0; j < n; ++j) v(i, j) = false;
  for (std::size_t i = 0; i < c.agents.size(); ++i)
    for (int nb : c.agents[i].neighbors)
      v(static_cast<pyb::ssize_t>(i), static_cast<pyb::ssize_t>(index_of(c, nb))) = true;
  return a;
}

// (K, leaders, dimension): the leaders' positions at each waypoint, leader order.
pyb::array_t<double> waypoints(const TeamConfig& c) {
  const PlanTrajectory plan(c.plan, c.leader_ids(), c.leader_reference());
  const auto& ends = plan.segment_end_positions();
  const auto k = static_cast<pyb::ssize_t>(ends.size());
  const auto l = static_cast<pyb::ssize_t>(c.leader_ids().size());
  const auto d = static_cast<pyb::ssize_t>(c.team.dimension);
  pyb::array_t<double> a({k, l, d});
  auto v = a.mutable_unchecked<3>();
  for (pyb::ssize_t w = 0; w < k; ++w)
    for (pyb::ssize_t i = 0; i < l; ++i)
      for (pyb::ssize_t x = 0; x < d; ++x) v(w, i, x) = ends[static_cast<std::size_t>(w)](i, x);
  return a;
}

pyb::array_t<double> waypoint_times(const TeamConfig& c) {
  const PlanTrajectory plan(c.plan, c.leader_ids(), c.leader_reference());
  const auto& t = plan.waypoint_times();
  pyb::array_t<double> a(static_cast<pyb::ssize_t>(t.size()));
  auto v = a.mutable_unchecked<1>();
  for (std::size_t i = 0; i < t.size(); ++i) v(static_cast<pyb::ssize_t>(i)) = t[i];
  return a;
}

pyb::object check(const Team& t) {
  const plan::Report r = plan::analyse(t.cfg);
  std::ostringstream text;
  plan::print_text(r, text);
  return pyb::module_::import("continuum.results")
      .attr("CheckResult")(to_python(plan::to_json(r)), text.str());
}

tg::Layout layout_of(const std::string& s) {
  if (s == "hex") return tg::Layout::kHex;
  if (s == "grid") return tg::Layout::kGrid;
  if (s == "random") return tg::Layout::kRandom;
  raise_error("GenerateError", "layout must be hex, grid or random, found '" + s + "'");
}

FollowerMode follower_mode_of(const std::string& s, const char* error) {
  if (s == "global") return FollowerMode::kGlobal;
  if (s == "local") return FollowerMode::kLocal;
  raise_error(error, "follower_mode must be local or global, found '" + s + "'");
}

Team generate(int agents, int dimension, const std::string& layout, std::uint64_t seed,
              std::optional<double> spacing, double epsilon, double delta,
              const std::string& follower_mode, std::optional<double> comm_radius,
              double min_weight, const std::string& plan, double altitude, double min_height,
              const std::string& path) {
  tg::Options o;
  o.agents = agents;
  o.dimension = dimension;
  o.layout = layout_of(layout);
  o.seed = seed;
  if (spacing) o.spacing_m = *spacing;
  o.widen_spacing = !spacing;  // as continuum-team without --spacing
  o.epsilon_m = epsilon;
  o.delta_m = delta;
  o.follower_mode = follower_mode_of(follower_mode, "GenerateError");
  if (comm_radius) o.comm_radius_m = *comm_radius;
  o.min_weight = min_weight;
  o.altitude_m = altitude;
  o.min_height_m = min_height;
  if (plan == "contract")
    o.plan = tg::PlanKind::kContract;
  else if (plan == "rotate")
    o.plan = tg::PlanKind::kRotate;
  else
    raise_error("GenerateError", "plan must be contract or rotate, found '" + plan + "'");
  std::string yaml_text;
  {
    pyb::gil_scoped_release nogil;
    try {
      yaml_text = tg::generate(o, tg::command_line(o)).yaml;
    } catch (const tg::UnfitError& e) {
      pyb::gil_scoped_acquire gil;
      raise_error("UnfitError", pyb::make_tuple(e.what(), e.agent()));
    } catch (const tg::GenerateError& e) {
      pyb::gil_scoped_acquire gil;
      raise_error("GenerateError", pyb::make_tuple(e.what(), e.agent()));
    }
  }
  if (!path.empty()) {
    write_text(path, yaml_text);
    return Team::load(path, {});
  }
  auto dir = std::make_shared<launch::TempDir>("continuum-team");
  const std::string file = dir->path() + "/team.yaml";
  write_text(file, yaml_text);
  return Team::load(file, {}, dir);
}

// continuum-plan design: the designed team, its report in team.design.
pyb::tuple design(const std::string& mission, const std::vector<std::string>& sets,
                  const std::string& output, bool max_margin) {
  MissionFile mf;
  try {
    mf = load_mission(mission, sets);
  } catch (const yaml::ConfigError& e) {
    raise_error("ConfigError", e.what());
  }
  if (max_margin) {
    if (!mf.mission.max_duration_s)
      raise_error("ConfigError", "--max-margin needs mission.max_duration (s)");
    mf.mission.objective = DesignObjective::kMaxMargin;
  }
  Design d;
  try {
    pyb::gil_scoped_release nogil;
    d = design_plan(mf.mission);
  } catch (const std::invalid_argument& e) {
    raise_error("ConfigError", mission + ": " + e.what());
  }
  std::shared_ptr<launch::TempDir> dir;
  std::string file = output;
  if (file.empty()) {
    dir = std::make_shared<launch::TempDir>("continuum-design");
    file = dir->path() + "/team.yaml";
  }
  const pyb::object report = to_python(plan::design_json(mf, d, file));
  if (!d.feasible)
    raise_error("NoSafePlanError", pyb::make_tuple(std::string("no safe plan: ") +
                                                       to_string(d.refused_by) + ": " + d.reason,
                                                   report));
  write_text(file, designed_config_yaml(mf, d, plan::design_header(mission, d, file)));
  return pyb::make_tuple(Team::load(file, {}, dir), report);
}

}  // namespace

Team Team::load(std::string path, std::vector<std::string> sets,
                std::shared_ptr<launch::TempDir> owned) {
  Team t;
  t.path = std::move(path);
  t.sets = std::move(sets);
  t.owned = std::move(owned);
  try {
    t.cfg = load_team_config(t.path, t.sets);
  } catch (const yaml::ConfigError& e) {
    raise_error("ConfigError", e.what());
  }
  return t;
}

void bind_team(pyb::module_& m) {
  pyb::class_<Team>(m, "Team", pyb::dynamic_attr(),
                    R"(A team configuration: a YAML file and the --set overrides applied to it.

Everything about a team reads from what the tools load: a check is
`continuum-plan check FILE --set ...`, a flight `continuum-launch FILE --set ...`.
Make one with Team.load, Team.generate or continuum.design; with_overrides
returns a changed copy.)")
      .def_static(
          "load",
          [](const std::filesystem::path& path, const pyb::object& o) {
            return Team::load(path.string(), overrides(o));
          },
          arg("path"), arg("overrides") = pyb::none(),
          "Loads and validates a team configuration (YAML), with optional overrides ({key.path: "
          "value} or ['key.path=value', ...], as --set). Raises ConfigError naming "
          "file:line:column.")
      .def_static("generate", &generate, pyb::kw_only(), arg("agents"), arg("dimension") = 2,
                  arg("layout") = "hex", arg("seed") = 1, arg("spacing") = pyb::none(),
                  arg("epsilon") = 0.28, arg("delta") = 0.40, arg("follower_mode") = "global",
                  arg("comm_radius") = pyb::none(), arg("min_weight") = 0.05,
                  arg("plan") = "contract", arg("altitude") = 1.5, arg("min_height") = 0.5,
                  arg("path") = "",
                  "Generates a team as `continuum-team generate` does (same options, metres). "
                  "spacing=None is the default 2 m, which a local-mode team widens to the "
                  "smallest spacing that fits, as continuum-team without --spacing does. "
                  "Written to `path`, or to a temporary file kept while the team lives. Raises "
                  "GenerateError (UnfitError when a local-mode team does not fit Theorem 1).")
      .def(
          "with_overrides",
          [](const Team& t, const pyb::object& o) {
            auto sets = t.sets;
            for (auto& s : overrides(o)) sets.push_back(std::move(s));
            return Team::load(t.path, std::move(sets), t.owned);
          },
          arg("overrides"),
          "A new team with these overrides after the team's own ({key.path: value}, as --set).")
      .def(
          "save",
          [](const Team& t, const std::filesystem::path& path) {
            write_text(path.string(), team_yaml(t));
          },
          arg("path"),
          "Writes the team's YAML to `path` (the file as it is, or with the overrides applied).")
      .def("check", &check,
           "The pre-flight check (continuum-plan check): a CheckResult whose to_dict() is "
           "`continuum-plan check --json`.")
      .def_property_readonly(
          "yaml", [](const Team& t) { return team_yaml(t); }, "The team's YAML, overrides applied.")
      .def_readonly("file", &Team::path, "The YAML file the team loads from.")
      .def_readonly("overrides", &Team::sets, "The --set overrides, in order.")
      .def_property_readonly(
          "fingerprint", [](const Team& t) { return fingerprint_hex(t.cfg.fingerprint); },
          "The configuration's fingerprint, as the tools print it.")
      .def_property_readonly(
          "dimension", [](const Team& t) { return t.cfg.team.dimension; }, "2 or 3.")
      .def_property_readonly(
          "epsilon", [](const Team& t) { return t.cfg.team.epsilon_m; },
          "team.epsilon: radius of a vehicle's ball (m).")
      .def_property_readonly(
          "delta", [](const Team& t) { return t.cfg.team.delta_m; },
          "team.delta: the bound on global deviation (m).")
      .def_property_readonly(
          "follower_mode", [](const Team& t) { return mode_name(t.cfg.team.follower_mode); },
          "'global' or 'local'.")
      .def_property_readonly(
          "interface", [](const Team& t) { return to_string(t.cfg.vehicle.interface); },
          "vehicle.interface: 'motors' or 'setpoint'.")
      .def_property_readonly(
          "agents",
          [](const Team& t) {
            std::vector<int> ids;
            for (const auto& a : t.cfg.agents) ids.push_back(a.id);
            return ids_array(ids);
          },
          "Agent ids in file order, shape (N,).")
      .def_property_readonly(
          "roles",
          [](const Team& t) {
            std::vector<std::string> r;
            for (const auto& a : t.cfg.agents) r.push_back(role_name(a.role));
            return r;
          },
          "'leader' or 'follower' per agent, in agent order.")
      .def_property_readonly(
          "leaders", [](const Team& t) { return ids_array(t.cfg.leader_ids()); },
          "Leader ids, shape (L,).")
      .def_property_readonly(
          "followers", [](const Team& t) { return ids_array(t.cfg.follower_ids()); },
          "Follower ids, shape (F,).")
      .def_property_readonly(
          "positions", [](const Team& t) { return positions(t.cfg); },
          "Reference configuration r_i,0, shape (N, dimension), m.")
      .def_property_readonly(
          "in_neighbours",
          [](const Team& t) {
            pyb::dict d;
            for (const auto& a : t.cfg.agents)
              if (a.role == Role::kFollower) d[pyb::int_(a.id)] = ids_array(a.neighbors);
            return d;
          },
          "{follower id: in-neighbour ids (numpy)}.")
      .def_property_readonly(
          "adjacency", [](const Team& t) { return adjacency(t.cfg); },
          "A[i, j] true when agent j (agent order) is an in-neighbour of agent i, shape (N, N).")
      .def_property_readonly(
          "weights", [](const Team& t) { return weights(t.cfg); },
          "W[i, j] = w_ij, follower i's weight of in-neighbour j (agent order), shape (N, N).")
      .def_property_readonly(
          "waypoints", [](const Team& t) { return waypoints(t.cfg); },
          "The leaders' positions at each waypoint, shape (K, L, dimension), leader order, m.")
      .def_property_readonly(
          "waypoint_times", [](const Team& t) { return waypoint_times(t.cfg); },
          "When the plan reaches each waypoint, shape (K,), s after mission start.")
      .def("__repr__", [](const Team& t) {
        std::string s = "<continuum.Team " + t.path;
        for (const auto& o : t.sets) s += " --set " + o;
        return s + ": " + std::to_string(t.cfg.agents.size()) + " agents>";
      });

  m.def(
      "_design",
      [](const std::string& mission, const pyb::object& o, const std::string& output,
         bool max_margin) { return design(mission, overrides(o), output, max_margin); },
      arg("mission"), arg("overrides") = pyb::none(), arg("output") = "",
      arg("max_margin") = false);
}

}  // namespace continuum::py
