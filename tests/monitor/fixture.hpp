// A small team whose margins are easy to compute by hand: leaders on a 3-4-5
// right triangle (0,0), (4,0), (0,3) and one follower at (1,1), which is 1 m
// from every edge. The plan translates the team by (1, 0) in 2 s, then holds
// 1 s: phases "segment 1 (0->1)" = [0, 2) and "hold 1" = [2, 3].
#pragma once

#include <algorithm>
#include <functional>
#include <string>

#include "continuum/config.hpp"
#include "continuum/monitor/assembler.hpp"
#include "continuum/monitor/evaluator.hpp"
#include "continuum/monitor/session.hpp"
#include "continuum/yaml_node.hpp"

namespace continuum::monitor::testing {

inline const char* kTeamYaml = R"(
team: {dimension: 2, epsilon: 0.28, delta: 0.4, altitude: 1.5}
agents:
  - {id: 1, role: leader, position: [0.0, 0.0]}
  - {id: 2, role: leader, position: [4.0, 0.0]}
  - {id: 3, role: leader, position: [0.0, 3.0]}
  - {id: 4, role: follower, position: [1.0, 1.0], neighbors: [1, 2, 3]}
plan:
  segment_duration: 2.0
  waypoints:
    - {scale: 1.0}
    - {translate: [1.0, 0.0], hold: 1.0}
)";

inline const char* kSingleYaml = R"(
team: {dimension: 2, epsilon: 0.28, delta: 0.4, altitude: 1.5}
agents:
  - {id: 7, role: leader, position: [0.0, 0.0]}
plan:
  segment_duration: 2.0
  waypoints:
    - leaders: {7: [0.0, 0.0]}
    - leaders: {7: [1.0, 0.0]}
)";

inline TeamConfig team_config(const char* yaml = kTeamYaml) {
  return parse_team_config(yaml::load_string(yaml, "team.yaml"));
}

/// A state with the agent at `r`, tracking `desired` (local and global).
inline StateFrame state(int id, std::uint64_t tick, double t, const Vec3& r, const Vec3& desired,
                        FlightMode mode = FlightMode::kMission, bool complete = false) {
  StateFrame f;
  f.id = id;
  f.tick = tick;
  f.stamp_s = t;
  f.mode = mode;
  f.position_m = r;
  f.desired_position_m = desired;
  f.global_desired_m = desired;
  f.mission_complete = complete;
  return f;
}

/// A sample with every agent at `r` (estimate and truth), tracking `desired`.
inline AgentInput agent_at(const Vec3& r, const Vec3& desired,
                           FlightMode mode = FlightMode::kMission) {
  AgentInput a;
  a.mode = mode;
  a.position_m = r;
  a.truth_m = r;
  a.estimate_m = r;
  a.local_desired_m = desired;
  a.reported_global_m = desired;
  return a;
}

using Offset = std::function<Vec3(int id, double tau)>;

struct Flight {
  double mission_start_s = 1.0;
  double end_s = 5.0;              // plan ends at 4.0 s (3 s plan)
  std::size_t mission_after = 10;  // the MissionCommand arrives after this many ticks
  bool truth = true;
  Offset offset = [](int, double) { return Vec3::Zero(); };
  std::uint64_t fingerprint = 0;
  /// Called before each tick's states: extra (e.g. hostile) frames for the session.
  std::function<void(Session&, std::uint64_t tick, double t)> inject;
  /// Whether agent id publishes at time t (default: always); the truth goes on.
  std::function<bool(int id, double t)> sends = [](int, double) { return true; };
  /// Whether vehicle id is down (on the ground, crashed, motors stopped) at
  /// time t, in the ground truth (default: never; the synthetic team hovers).
  std::function<bool(int id, double t)> down = [](int, double) { return false; };
  /// Changes an agent's state before it is sent (default: none).
  std::function<void(StateFrame&, double tau)> edit;
};

// 60 Hz states (every 7th 400 Hz tick, close enough for a synthetic flight):
// every agent on its plan position plus the offset, tracking the plan; they
// report mission_complete 0.5 s after the plan ends. Returns the number of
// samples inside the mission phase.
inline std::size_t fly(Session& s, const Flight& f) {
  const Evaluator& ev = s.evaluator();
  const double T = ev.plan_duration_s();
  std::size_t judged = 0;
  for (std::uint64_t k = 0;; ++k) {
    const std::uint64_t tick = 7 * k;
    const double t = static_cast<double>(tick) / 400.0;
    if (t > f.end_s) break;
    if (k == f.mission_after) {
      MissionFrame m;
      m.mission_start_time_s = f.mission_start_s;
      m.config_fingerprint = f.fingerprint;
      s.on_mission(m);
    }
    const double tau = t - f.mission_start_s;
    if (tau >= 0.0 && tau <= T) ++judged;
    if (f.inject) f.inject(s, tick, t);
    TruthFrame truth;
    truth.tick = tick;
    truth.time_s = t;
    for (int id : ev.ids()) {
      const Vec3 desired = ev.global_desired(id, std::clamp(tau, 0.0, T));
      const Vec3 r = desired + f.offset(id, tau);
      const FlightMode mode = tau < 0.0  ? FlightMode::kHold
                              : tau <= T ? FlightMode::kMission
                                         : FlightMode::kLanded;
      auto st = state(id, tick, t, r, desired, mode, tau > T + 0.5);
      st.config_fingerprint = f.fingerprint;
      if (f.edit) f.edit(st, tau);
      if (f.sends(id, t)) s.on_state(st);
      truth.positions_m[id] = r;
      if (f.down(id, t)) truth.down.insert(id);
    }
    if (f.truth) s.on_truth(truth);
    s.process();
  }
  return judged;
}

/// An evaluation at plan time `tau` (time 100 s + tau) in which agent `id`'s
/// margin of `c` is margin(id, c) and both its deviations are `deviation_m`.
inline Evaluation evaluation(const Evaluator& ev, double tau,
                             const std::function<double(int, Constraint)>& margin,
                             bool judged = true, double deviation_m = 0.1) {
  Evaluation e;
  e.time_s = 100.0 + tau;
  e.plan_time_s = tau;
  e.phase = ev.phase_index(tau);
  e.judged = judged;
  e.min_singular_value = 1.0;
  for (int id : ev.ids()) {
    AgentResult a;
    a.id = id;
    a.leader = ev.is_leader(id);
    a.containment_margin_m = margin(id, Constraint::kContainment);
    a.collision_margin_m = margin(id, Constraint::kCollision);
    a.local_margin_m = margin(id, Constraint::kLocalDeviation);
    a.global_margin_m = margin(id, Constraint::kGlobalDeviation);
    a.obstacle_margin_m = margin(id, Constraint::kObstacle);
    a.local_deviation_m = a.global_deviation_m = deviation_m;
    e.agents.push_back(a);
  }
  return e;
}

}  // namespace continuum::monitor::testing
