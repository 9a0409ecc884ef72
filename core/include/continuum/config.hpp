// The team configuration: one YAML file describes a team and its flight
// (schema in docs/config.md). Loading validates everything; any problem is a
// yaml::ConfigError naming file, line, column and what is wrong.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "continuum/control_params.hpp"
#include "continuum/fault_params.hpp"
#include "continuum/obstacles.hpp"
#include "continuum/sim_params.hpp"
#include "continuum/yaml_node.hpp"

namespace continuum {

enum class Role { kLeader, kFollower };

/// How followers form their local desired position (the paper's two modes).
enum class FollowerMode {
  kLocal,   ///< weighted sum of in-neighbours' actual (published) positions
  kGlobal,  ///< "pre-set waypoints": weighted sum of leaders' desired positions, r_HT
};

struct AgentSpec {
  int id = 0;
  Role role = Role::kLeader;
  Eigen::VectorXd position_m;  ///< reference configuration r_i,0 (team.dimension entries)
  std::vector<int> neighbors;  ///< in-neighbour ids (followers only), dimension+1 of them
};

struct TeamSpec {
  int dimension = 2;
  double epsilon_m = 0.0;   ///< radius of the ball enclosing one vehicle
  double delta_m = 0.0;     ///< bound on deviation from the global desired position
  double altitude_m = 1.5;  ///< 2-D: the formation's flight altitude; 3-D: 0 (unused)
  /// 3-D only: every vehicle's ball grown by delta stays this high above the
  /// ground along the whole plan (z_HT - epsilon - delta >= min_height).
  double min_height_m = 0.5;
  FollowerMode follower_mode = FollowerMode::kGlobal;
  /// follower_mode local only: bound on each vehicle's deviation from its
  /// *local* desired position (delta_l, m); absent, delta_m. The followers'
  /// global deviation is then bounded per follower by local_comm_bound.
  std::optional<double> delta_local_m;
  /// delta_l: delta_local_m in local mode when given, delta_m otherwise.
  double local_delta_m() const { return delta_local_m.value_or(delta_m); }
};

/// One waypoint of the leaders' flight, resolved to explicit leader positions.
struct PlanWaypoint {
  std::map<int, Eigen::VectorXd> leaders;  ///< leader id -> position (m)
  double duration_s = 0.0;                 ///< time of the segment that ends here (0 for the first)
  double hold_s = 0.0;                     ///< rest at this waypoint after arriving
};

struct PlanSpec {
  double segment_duration_s = 3.75;
  /// When set, each segment is flown with the paper's midpoint-speed variant:
  /// the quintic's speed at mid-segment is v_max along the waypoint direction.
  std::optional<double> v_max_m_s;
  std::vector<PlanWaypoint> waypoints;  ///< first one is where the flight starts

  /// Seconds of the segment that ends at waypoint k >= 1: its duration_s, or
  /// segment_duration_s when that is 0 (a plan built in code; the parser fills
  /// every duration).
  double segment_time_s(std::size_t k) const {
    const double d = waypoints.at(k).duration_s;
    return d > 0.0 ? d : segment_duration_s;
  }
};

/// What DDS Security protects each sample with (governance data_protection_kind).
enum class Protection {
  kEncrypt,  ///< AES-GCM: nobody without the team's keys reads or forges a sample
  kSign,     ///< AES-GMAC: readable on the wire, but nobody can forge or alter one
};

/// The `security` section (docs/security.md): DDS Security for the team's processes.
struct SecurityParams {
  bool enabled = false;  ///< key enabled: continuum-launch runs secured, as with --secure
  /// key pki: the team's PKI directory (continuum-pki); empty: continuum-launch
  /// creates one for the run. Relative to the current directory.
  std::string pki;
  Protection protection = Protection::kEncrypt;  ///< key protection: encrypt | sign
  int domain_min = 0;  ///< key domains: [min, max], the DDS domains the governance admits
  int domain_max = 232;
  double validity_days = 365.0;  ///< key validity_days: lifetime of certificates and grants
  std::string organization = "Continuum";  ///< key organization: O= of every subject
  /// key renew_after (s, wall): a secured process still waiting for its team
  /// renews its participant once a peer's handshake has been pending this
  /// long (handshakes.hpp); 0: never.
  double renew_after_s = 5.0;
  int max_renewals = 3;  ///< key max_renewals: per process
};

/// The onboard guard (agent/include/continuum/guard.hpp, docs/reliability.md):
/// on a containment or separation breach deeper than margin_m the vehicle
/// holds, then lands. Off unless the config turns it on (designed plans do).
struct GuardParams {
  bool enabled = false;
  double margin_m = 0.05;  ///< breach depth (m) tolerated before the failsafe
};

/// What an agent process exchanges with its vehicle (docs/config.md `vehicle`).
enum class VehicleInterface {
  /// The paper's vehicle: the whole flight stack runs in the agent process and
  /// closes the 400 Hz attitude and motor loop with the simulator over DDS.
  kMotors,
  /// A companion computer and its autopilot: the agent sends trajectory
  /// setpoints at the state rate and receives odometry; the autopilot (the same
  /// estimator, controllers and mixer) runs beside the physics in the simulator.
  kSetpoint,
  /// A PX4 autopilot over its uXRCE-DDS topics (docs/px4.md): the agent flies
  /// it in offboard mode with PX4's own types, topics, frames and QoS; the
  /// simulator answers as PX4 does, with the setpoint interface's autopilot.
  kPx4,
};

/// PX4 message layouts the px4 interface speaks (idl/px4/).
enum class Px4Messages { kV1_14, kV1_15, kV1_16 };

/// One agent's PX4 vehicle: its uXRCE-DDS instance and topic namespace.
struct Px4Vehicle {
  int instance = 0;  ///< PX4's instance N: MAV_SYS_ID = N + 1 is the commands' target
  std::string ns;    ///< topic namespace ("" : none, rt/fmu/...; "px4_1": rt/px4_1/fmu/...)
  int system_id() const { return instance + 1; }
};

/// The `vehicle.px4` section (docs/config.md, docs/px4.md).
struct Px4Params {
  Px4Messages messages = Px4Messages::kV1_15;  ///< key messages: v1.14 | v1.15 | v1.16
  /// key stream_before_offboard (s): the offboard stream (OffboardControlMode
  /// and setpoints) flows this long before the agent asks for offboard mode.
  double stream_before_offboard_s = 1.0;
  /// key ack_timeout (s): a command unanswered this long is sent again...
  double ack_timeout_s = 0.5;
  /// key command_attempts: ...this many times in all, then the agent gives up.
  int command_attempts = 3;
  /// key odometry_timeout (s): a flying agent without VehicleOdometry this long fails safe.
  double odometry_timeout_s = 0.5;
  /// key agents: per agent id, {instance, namespace}; an agent not listed is
  /// instance = its index in the agents list, namespace px4_<instance> (none for 0).
  std::map<int, Px4Vehicle> agents;
  /// Simulator only (tests): key deny_arming, the agents whose vehicles deny arming.
  std::vector<int> deny_arming;
  /// Simulator only (tests): key leave_offboard {agent, at}: that vehicle
  /// leaves offboard at simulated time `at` (s), as PX4 does on a mode switch
  /// by its pilot, and runs its offboard-loss failsafe. agent 0: none.
  int leave_offboard_agent = 0;
  double leave_offboard_at_s = 0.0;
};

/// The `vehicle` section.
struct VehicleInterfaceParams {
  VehicleInterface interface =
      VehicleInterface::kMotors;  ///< key interface: motors | setpoint | px4
  /// key setpoint_timeout (s, simulated): the autopilot that has had no
  /// setpoint for this long holds its position (PX4's offboard loss, COM_OF_LOSS_T)...
  double setpoint_timeout_s = 0.5;
  /// key setpoint_loss_hold (s, simulated): ...for this long, then lands.
  double setpoint_loss_hold_s = 1.0;
  /// key command_timeout (s, simulated): motors interface: the simulated
  /// vehicle's ESCs stop driving the motors once no MotorCommand has come for
  /// this long (signal loss; sim::EscWatchdog), until one comes.
  double command_timeout_s = 0.5;
  Px4Params px4;  ///< the `vehicle.px4` section (interface px4)
};

/// Whether the agent sends setpoints (setpoint or px4): the flight stack's
/// outer half runs in the agent, the autopilot beside the physics.
inline bool flies_setpoints(VehicleInterface v) { return v != VehicleInterface::kMotors; }

struct TeamConfig {
  std::string file;
  TeamSpec team;
  std::vector<AgentSpec> agents;  ///< in file order
  PlanSpec plan;
  SimulationParams sim;
  ControlParams control;
  FaultParams faults;       ///< the `faults` section: what receivers reject (docs/reliability.md)
  SecurityParams security;  ///< the `security` section (docs/security.md)
  /// The `obstacles` section: what the bounding simplex and every vehicle must
  /// never touch (`continuum-plan check`, the monitor).
  std::vector<Obstacle> obstacles;
  GuardParams guard;               ///< the `guard` section
  VehicleInterfaceParams vehicle;  ///< the `vehicle` section
  /// Hash of the canonical (post-override) configuration; teammates compare it.
  std::uint64_t fingerprint = 0;

  const AgentSpec& agent(int id) const;  ///< throws std::out_of_range
  std::vector<int> leader_ids() const;   ///< in file order
  std::vector<int> follower_ids() const;
  /// P0: the leaders' reference positions, one row per leader in leader_ids()
  /// order (leaders x team.dimension, m). Throws std::invalid_argument if a
  /// position has the wrong size.
  Eigen::MatrixXd leader_reference() const;
  /// One leader and no other agent: the single-vehicle characterisation team,
  /// to which the formation checks (weights, Theorem 1) do not apply.
  bool single_vehicle() const;
  /// Agent id's PX4 vehicle (vehicle.px4.agents, or the default of its index).
  Px4Vehicle px4_vehicle(int id) const;
};

const char* to_string(Protection p);        ///< "encrypt" / "sign"
const char* to_string(VehicleInterface v);  ///< "motors" / "setpoint" / "px4"
const char* to_string(Px4Messages m);       ///< "v1.14" / "v1.15" / "v1.16"

/// Loads, applies `--set` overrides, validates. Throws yaml::ConfigError.
TeamConfig load_team_config(const std::string& file,
                            const std::vector<std::string>& overrides = {});
TeamConfig parse_team_config(const yaml::Node& root);
/// A mission file's team (docs/config.md, `continuum-plan design`): the team
/// config's sections without `plan` and `team.delta`, which the designer
/// makes, plus the `mission` section the caller parses. Throws yaml::ConfigError.
TeamConfig parse_mission_team(const yaml::Node& root);
/// The `obstacles` list: `{name, polygon: [[x, y], ...]}` (2-D, convex hull of
/// the points) or `{name, box: {min: [...], max: [...]}}` (2-D or 3-D).
std::vector<Obstacle> parse_obstacles(const yaml::Node& list, int dimension);

/// The document as block YAML with map keys sorted and every scalar quoted:
/// key order, comments, flow/block style and quoting do not change it.
std::string canonical_yaml(const yaml::Node& root);
/// 64-bit FNV-1a; TeamConfig::fingerprint is fnv1a64(canonical_yaml(root)).
std::uint64_t fnv1a64(std::string_view bytes);
/// A fingerprint as the tools print it: 0x and 16 hex digits.
std::string fingerprint_hex(std::uint64_t fingerprint);

}  // namespace continuum
