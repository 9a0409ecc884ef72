// The simulator's DDS node: wires sim::World to per-vehicle topics and owns
// the clock. Motors interface: tick k's SensorFrames go out, and in lockstep
// the world advances only when every vehicle's MotorCommand for tick k is in.
// Setpoint interface: the vehicles' autopilots (sim::Autopilots) fly beside
// the physics every tick; at each state tick the VehicleFrames go out, and in
// lockstep the world advances the next state period only when every
// vehicle's SetpointCommand for that tick is in. Real time: ticks are paced by
// the wall clock and a late answer is replaced by the last one, for
// vehicle.command_timeout at most (then the ESCs stop driving the motors,
// sim::EscWatchdog). The round's rules (re-send, give up, all done) are
// sim::LockstepRound's, what a lost vehicle does is sim::lose_vehicle's.
// PX4 interface: the setpoint interface's exchange on PX4's own topics, types
// and QoS, PX4's offboard rules sim::Px4Vehicle's (docs/px4.md).
// Injected faults and the launcher's evidence go through sim::FaultLink
// (fault_link.hpp, sim_faults.cpp): at a fault's tick the clock holds, in
// lockstep, until the launcher has acted.
//
// Topics (docs/topics.md), with their QoS preset (dds::Qos):
//   writes continuum/sim/vehicle/<id>/sensors   kStream   (DEADLINE in real time), motors
//          continuum/sim/vehicle/<id>/odometry  kStream   (DEADLINE in real time), setpoint
//          continuum/sim/ground_truth           kLossless (state DEADLINE)
//          continuum/sim/alive                  liveliness token (MANUAL_BY_TOPIC)
//          continuum/sim/fault_notice           kLatched, with --fault or --launcher-evidence
//   reads  continuum/agent/<id>/motor_command   kStream   (DEADLINE in real time), motors
//          continuum/agent/<id>/setpoint        kStream   (DEADLINE in real time), setpoint
//          continuum/agent/<id>/alive           each agent's token
//   px4:   writes rt/[<ns>/]fmu/out/vehicle_odometry, vehicle_status[_v1], vehicle_command_ack
//                 kPx4Out; reads rt/[<ns>/]fmu/in/trajectory_setpoint, offboard_control_mode,
//                 vehicle_command kPx4In (per vehicle; <ns> vehicle.px4, docs/topics.md)
//          continuum/mission                    kLatched
//          continuum/launch/evidence            kLatched, with --fault or --launcher-evidence
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "continuum.h"
#include "continuum/config.hpp"
#include "continuum/dds/alive.hpp"
#include "continuum/dds/dds.hpp"
#include "continuum/fault_schedule.hpp"
#include "continuum/peer_health.hpp"
#include "continuum/sim/lockstep_round.hpp"
#include "continuum/sim/world.hpp"
#include "continuumPubSubTypes.h"
#include "fault_link.hpp"

namespace continuum::sim {

struct SimNodeOptions {
  int domain_id = 0;
  TimeMode time_mode = TimeMode::kLockstep;
  double max_sim_time_s = 0.0;       ///< 0: run until stopped
  double lockstep_timeout_s = 10.0;  ///< wall time an agent may take to answer one tick
  /// Ground-truth readers (monitors, loggers) the first tick waits for: a
  /// volatile writer drops what it writes before a reader has matched.
  int truth_readers = 0;
  std::string security_dir;   ///< this process's DDS Security identity; empty: none
  std::vector<Fault> faults;  ///< --fault: injected at their simulated times
  /// The launcher started every agent and reports their ends
  /// (LockstepRound::trust_evidence).
  bool launcher_evidence = false;
};

struct SimStats {
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  std::uint64_t ticks = 0;
  std::uint64_t exchanges = 0;  ///< ticks at which the vehicles' answers were collected
  std::uint64_t late_commands = 0;
  std::vector<int> crashes;
  std::size_t contacts = 0;
  std::map<int, std::uint64_t> mocap_lost;
  std::vector<int> unresponsive;  ///< agents that stopped answering in lockstep
  /// Agents whose command writer lost its liveliness (the process died) at
  /// `lost_at_s` (simulated time): the simulator went on without it. Motors
  /// interface: the vehicle's motors were stopped then. Setpoint interface:
  /// its autopilot, without setpoints, holds and lands.
  std::map<int, double> lost_agents;
  /// DEADLINEs missed during the flight (wall clock; in lockstep, moments the
  /// exchange fell that far behind real time): offered by the sensor-frame
  /// writers (all vehicles), requested by each vehicle's command reader.
  std::uint64_t sensor_deadlines_missed = 0;
  std::map<int, std::uint64_t> command_deadlines_missed;
  /// Times a live vehicle's ESCs stopped driving its motors (no MotorCommand
  /// for vehicle.command_timeout, real time), per agent.
  std::map<int, std::uint64_t> command_timeouts;
  bool flight_done = false;  ///< every agent landed after its plan
  /// Setpoints rejected (an infinite component), per agent.
  std::map<int, std::uint64_t> rejected_setpoints;
  /// Wall time from sending tick k's frames to the last answer of tick k (us),
  /// lockstep only, per exchange.
  std::vector<float> roundtrip_us;
  struct FaultDue {
    std::string spec;  ///< to_spec()
    std::uint64_t tick;
    double time_s;
  };
  std::vector<FaultDue> faults;       ///< the injected faults that fell due, in order
  bool fault_hold_timed_out = false;  ///< the launcher never said it acted
};

class SimNode {
 public:
  SimNode(const TeamConfig& cfg, const SimNodeOptions& opt);
  ~SimNode();

  /// Runs until `stop` becomes true, max_sim_time is reached, or an agent stops
  /// answering (lockstep). Returns false in the last case.
  bool run(const std::atomic<bool>& stop);
  SimStats stats() const;

 private:
  /// The team's vehicle links of one interface, chosen once from
  /// vehicle.interface (vehicle_links.cpp): each vehicle's frame writer and
  /// answer reader, and what the answers drive in the world. Motors: sensor
  /// frames out, motor commands in, each vehicle's ESCs (EscWatchdog).
  /// Setpoint: odometry out, setpoints in, the vehicles' autopilots.
  class Links {
   public:
    virtual ~Links() = default;
    /// Whether tick k exchanges frames and answers.
    virtual bool exchange(std::uint64_t k) const = 0;
    virtual std::size_t matched(std::size_t i) const = 0;
    /// DEADLINEs missed by the frame writers.
    virtual std::uint64_t deadlines_missed() const = 0;
    /// Before the current tick's frames go out.
    virtual void sense() {}
    /// Vehicle i's frame of the current tick.
    virtual void publish(std::size_t i) = 0;
    /// Under mutex_, once the tick's answers are in: vehicle i flies on its
    /// latest answer. Returns whether it is down (the all-done rule).
    virtual bool fly(std::size_t i) = 0;
    /// Before the world steps.
    virtual void actuate() {}
  };
  class MotorLinks;
  class SetpointLinks;
  /// PX4: PX4's odometry, status and acks out, its setpoints, offboard
  /// stream and commands in (px4_links.cpp), one per message layout.
  template <class Layout>
  class Px4Links;
  std::unique_ptr<Links> make_links(double deadline_s);
  std::unique_ptr<Links> make_px4_links();

  struct Vehicle {
    int id;
    std::unique_ptr<dds::AliveWatch> alive;  ///< its agent's liveliness token
    bool lost_handled = false;               ///< lost (round_), and the world was told
  };

  bool realtime() const { return opt_.time_mode == TimeMode::kRealtime; }
  double now_s() const;
  bool wait_for_team(const std::atomic<bool>& stop);
  /// Lockstep: waits for the answers of the current round, re-sending its
  /// frames when told to; false when the round gave up.
  bool wait_for_answers(std::unique_lock<std::mutex>& lock, const std::atomic<bool>& stop);
  /// The vehicles' frames of the current tick.
  void publish_frames();
  void publish_truth();
  /// Locks mutex_ and hands vehicle `index`'s answer to the round: the lock
  /// comes back held when the answer counts, released otherwise.
  std::unique_lock<std::mutex> take_answer(std::size_t index, std::uint64_t tick, bool flight_done);
  void on_liveliness(std::size_t index, bool alive);
  void on_command_deadline(std::size_t index);
  /// Newly lost vehicles: what lose_vehicle does (run thread: the world is not shared).
  void handle_lost_vehicles();  ///< under mutex_
  /// At the top of tick k: announces and applies the faults due, then, in
  /// lockstep, holds until the launcher has acted (sim_faults.cpp). False
  /// when it never said so in time: the flight stops.
  bool hold_for_faults(const std::atomic<bool>& stop);
  void make_fault_link();
  void on_agent_gone(int id);
  /// Says which vehicles the round has just taken for lost, and why.
  void say_lost(const std::vector<AgentsHealth::Lost>& lost) const;

  TeamConfig cfg_;
  SimNodeOptions opt_;
  World world_;
  dds::Participant participant_;
  std::unique_ptr<dds::AliveToken> alive_;
  std::vector<Vehicle> vehicles_;
  std::unique_ptr<dds::Writer<msg::GroundTruth, msg::GroundTruthPubSubType>> truth_;
  std::unique_ptr<dds::Reader<msg::MissionCommand, msg::MissionCommandPubSubType>> mission_;

  mutable std::mutex mutex_;
  std::condition_variable cv_;
  LockstepRound round_;  ///< under mutex_: the answers and tokens of the agents (wall clock)
  std::atomic<bool> have_mission_{false};
  std::atomic<double> mission_start_s_{0.0};  ///< simulated s, from the MissionCommand
  bool mission_announced_ = false;            ///< run() thread
  std::atomic<double> world_time_s_{0.0};     ///< for messages from DDS threads
  SimStats stats_;
  msg::GroundTruth truth_msg_;         // reused: GroundTruth is large-ish
  std::unique_ptr<Links> links_;       ///< its readers call into everything above
  std::unique_ptr<FaultLink> faults_;  ///< last, likewise; null without faults and evidence
};

}  // namespace continuum::sim
