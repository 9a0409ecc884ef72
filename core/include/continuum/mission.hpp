// Mission files (docs/config.md, "Mission files"): what `continuum-plan
// design` reads, and the complete team configuration it writes.
#pragma once

#include <string>
#include <vector>

#include "continuum/config.hpp"
#include "continuum/designer.hpp"
#include "continuum/yaml_node.hpp"

namespace continuum {

struct MissionFile {
  TeamConfig team;  ///< team, agents, simulation, control, faults, obstacles, guard
  Mission mission;  ///< the designer's input, team and obstacles included
  YAML::Node root;  ///< the document after --set overrides
};

/// Loads and validates a mission file. Throws yaml::ConfigError naming file,
/// line and key for anything malformed (tools exit 2).
MissionFile load_mission(const std::string& file, const std::vector<std::string>& overrides = {});

/// The team configuration of a feasible design: the mission's sections with
/// the designed reference positions, team.delta = delta_g, the plan (explicit
/// leader waypoints with durations), and the guard on (unless the mission's
/// `guard.enabled` says otherwise). `header` becomes the leading comment.
std::string designed_config_yaml(const MissionFile& mf, const Design& d, const std::string& header);

}  // namespace continuum
