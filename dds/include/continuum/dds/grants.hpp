// Who may publish and subscribe to what: the least-privilege table of a team,
// computed from the same topic-name functions the nodes use (topics.hpp), so a
// permissions document (continuum-pki) cannot drift from the topics.
#pragma once

#include <string>
#include <vector>

#include "continuum/config.hpp"

namespace continuum::dds {

/// One process's identity and the topics it may use.
struct Grant {
  std::string identity;                ///< "agent<id>", "sim", "monitor" or "operator"
  std::vector<std::string> publish;    ///< exact topic names, sorted
  std::vector<std::string> subscribe;  ///< exact topic names, sorted
};

/// Identity names, also the CN of each process's certificate.
inline std::string agent_identity(int id) { return "agent" + std::to_string(id); }
inline const char* const kSimIdentity = "sim";
inline const char* const kMonitorIdentity = "monitor";
/// continuum-launch and any operator tool: the only one that writes the mission.
inline const char* const kOperatorIdentity = "operator";

/// Agent i publishes its motor command, state and alive token; it subscribes to
/// its own sensors, its in-neighbours' and the leaders' state and alive topics
/// (in either follower mode, so that `--set team.follower_mode=...` needs no
/// new PKI), the simulator's alive token and the mission.
Grant agent_grant(const TeamConfig& cfg, int id);
/// The simulator publishes every vehicle's sensors, the ground truth, its
/// alive token and its fault notices; it subscribes to motor commands, the
/// agents' alive tokens, the mission and the launcher's evidence.
Grant sim_grant(const TeamConfig& cfg);
/// The monitor only subscribes: states, alive tokens, ground truth, mission.
Grant monitor_grant(const TeamConfig& cfg);
/// The operator publishes the mission and the launcher's evidence, and reads
/// the states (to land the team on Ctrl-C) and the simulator's fault notices.
Grant operator_grant(const TeamConfig& cfg);
/// Every identity of the team: the agents in config order, sim, monitor, operator.
std::vector<Grant> team_grants(const TeamConfig& cfg);

}  // namespace continuum::dds
