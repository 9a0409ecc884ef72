// Limits the nodes apply to what they receive (the `faults:` config section,
// docs/config.md and docs/reliability.md): a sample outside them is rejected
// before it can reach a flight stack or a judgement.
#pragma once

#include "continuum/time_mode.hpp"
#include "continuum/yaml_node.hpp"

namespace continuum {

struct SampleLimits {
  /// key sample_max_future (s): a sample stamped later than the receiver's
  /// clock plus this is from the future. Teammates in lockstep are at most a
  /// control tick apart, so the default leaves room for real-time jitter.
  double max_future_s = 0.5;
  /// key sample_max_age (s): a sample older than the receiver's clock minus
  /// this is far in the past (a replay or a frozen publisher). Well above the
  /// 0.25 s neighbour timeout, which handles ordinary staleness.
  double max_age_s = 5.0;
  /// key sample_max_position (m): |coordinate| above this is out of range;
  /// the paper's arena is a few metres, the config allows up to 1e6 m.
  double max_position_m = 1.0e4;
  /// key sample_max_speed (m/s): |velocity component| above this is out of
  /// range (the vehicle's own limit is a few m/s).
  double max_speed_m_s = 100.0;
};

/// An impaired link (key faults.neighbor_link): what the receiving agent does
/// to its in-neighbours' states before using them. The simulator's mocap has
/// its own (simulation.mocap). Defaults: a perfect link.
struct LinkParams {
  double loss_probability = 0.0;  ///< key loss_probability: independent loss per sample
  /// Gilbert-Elliott burst loss, a two-state chain stepped once per sample
  /// (keys p_good_to_bad, p_bad_to_good, loss_in_bad), as in simulation.mocap.
  double p_good_to_bad = 0.0;
  double p_bad_to_good = 1.0;
  double loss_in_bad = 1.0;
  double latency_s = 0.0;  ///< key latency (s, simulated): added to every kept sample
  double jitter_s = 0.0;   ///< key jitter (s): extra delay, uniform in [0, jitter]
};

struct FaultParams {
  SampleLimits samples;
  LinkParams neighbor_link;
  /// key liveliness_lease (s, wall clock): lease of every process's liveliness
  /// token (continuum/agent/<id>/alive, continuum/sim/alive: MANUAL_BY_TOPIC,
  /// asserted every lease/3). A process killed with SIGKILL is declared lost
  /// this long after its last assertion. Longer than a loaded machine stalls a
  /// process (docs/reliability.md): a false loss stops a vehicle. Every other
  /// silence limit derives from it (health_limits, peer_health.hpp).
  double liveliness_lease_s = 0.5;
  /// key deadline_periods: DEADLINE (wall clock) of every periodic stream, in
  /// periods of its rate: states and ground truth at simulation.mocap.rate_hz (15 ->
  /// 250 ms at 60 Hz) in both modes; sensor frames and motor commands at
  /// simulation.control_rate (15 -> 37.5 ms at 400 Hz) with --realtime only.
  /// Offered by the writers and requested by the readers. With --realtime a
  /// miss acts; in lockstep (where wall time is not simulated time) it is
  /// counted and never changes the flight (docs/reliability.md).
  double deadline_periods = 15.0;
  /// key mocap_loss_land (s, simulated): an airborne vehicle without a mocap
  /// fix for longer than this enters failsafe (attitude held level, descent,
  /// landing in place). Shorter gaps are bridged by the estimator and counted.
  double mocap_loss_land_s = 0.5;
};

/// Reads the `faults` section. Absent keys keep their defaults; unknown keys
/// and bad values throw yaml::ConfigError.
FaultParams parse_fault_params(const yaml::Node& section);

/// How long (s, wall clock) a liveliness token must stay lost before its
/// process is taken for dead. Real time: at once (a lapsed lease is a lost
/// vehicle). Lockstep: three leases more, because a lockstep flight must not
/// change when a process only stalls (docs/reliability.md).
inline double confirm_loss_s(const FaultParams& f, TimeMode mode) {
  return mode == TimeMode::kLockstep ? 3.0 * f.liveliness_lease_s : 0.0;
}

/// The DEADLINE (s, wall clock) of a stream published at `rate_hz`.
inline double deadline_s(const FaultParams& f, double rate_hz) {
  return f.deadline_periods / rate_hz;
}

}  // namespace continuum
