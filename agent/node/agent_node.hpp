// The DDS node around one vehicle's flight stack. It owns its readers and
// writers but not the participant, so several vehicles can share one process
// (one DomainParticipant per process). Every decision (the mission's
// commands, teammates heard or silent, the lockstep wait, the simulator's
// loss) is the Supervisor's (continuum/agent/supervisor.hpp); the node
// converts messages, hands them over and acts on what it returns.
//
// Topics (docs/topics.md), with their QoS preset (dds::Qos):
//   writes continuum/agent/<id>/motor_command  kStream   (DEADLINE in real time), motors
//          continuum/agent/<id>/setpoint       kStream   (DEADLINE in real time), setpoint
//          continuum/agent/<id>/state          kLossless (state DEADLINE)
//          continuum/agent/<id>/alive          liveliness token (MANUAL_BY_TOPIC)
//   reads  continuum/sim/vehicle/<id>/sensors  kStream   (DEADLINE in real time), motors
//          continuum/sim/vehicle/<id>/odometry kStream   (DEADLINE in real time), setpoint
//          continuum/mission                   kLatched
//          continuum/agent/<j>/state           kLossless, in-neighbours j (local mode)
//                                              and every other leader
//          continuum/agent/<j>/alive           in-neighbours' and other leaders' tokens
//          continuum/sim/alive                 the simulator's token
//   px4:   PX4's topics instead of the setpoint pair (px4_link.hpp)
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <variant>

#include "continuum.h"
#include "continuum/agent/flight_stack.hpp"
#include "continuum/agent/supervisor.hpp"
#include "continuum/config.hpp"
#include "continuum/dds/alive.hpp"
#include "continuum/dds/dds.hpp"
#include "continuum/sample_check.hpp"
#include "continuumPubSubTypes.h"
#include "px4_link.hpp"

namespace continuum::agent {

struct AgentNodeOptions {
  /// Lockstep: wait (bounded) for in-neighbour states of the previous tick.
  TimeMode time_mode = TimeMode::kLockstep;
  /// Wall time to wait for them before flying on what is there.
  double neighbor_wait_s = kNeighborWait_s;
  double sim_silence_s = 0.0;  ///< 0: never; else exit when no sensor frame came for this long
  /// An injected link-cut (continuum-launch --fault link-cut@T:ID): no state
  /// stamped T (simulated s) or later is written, so the fault falls on the
  /// same state tick in every lockstep run.
  double link_cut_at_s = std::numeric_limits<double>::infinity();
};

class AgentNode {
 public:
  AgentNode(dds::Participant& participant, int id, const TeamConfig& cfg,
            const AgentNodeOptions& opt);
  ~AgentNode();
  AgentNode(const AgentNode&) = delete;
  AgentNode& operator=(const AgentNode&) = delete;

  /// Processes sensor frames until `stop`; returns when stopped.
  void run(const std::atomic<bool>& stop);

  const FlightStack& stack() const { return stack_; }
  /// True once every state reader whose samples a lockstep step waits for
  /// (the in-neighbours' and the other leaders') has matched its writer.
  bool in_neighbours_matched() const {
    for (const auto& r : neighbors_)
      if (r->matched() < 1) return false;
    for (const auto& r : leaders_)
      if (r->matched() < 1) return false;
    return true;
  }
  std::size_t in_neighbour_readers() const { return neighbors_.size(); }
  /// The simulator's frames for this vehicle (sensors or odometry) are matched.
  bool vehicle_link_matched() const {
    return (px4_ ? px4_->matched() : sensors_ ? sensors_->matched() : vehicle_->matched()) > 0;
  }
  /// px4: PX4 refused, left offboard, or stopped sending odometry (said on stderr).
  bool vehicle_failed() const { return px4_ && px4_->failed(); }
  /// The MissionCommand has reached the flight stack: the vehicle is flying its plan.
  bool mission_started() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return sup_.started();
  }
  /// Mocap fixes, IMU samples and attitude estimates of the sensor frames rejected.
  const RejectCounts& rejected_sensors() const { return sensor_gate_.rejects(); }
  /// The teammates' states, the simulator's loss and the refused mission
  /// (Supervisor::Report).
  Supervisor::Report report() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return sup_.report();
  }

 private:
  /// What the simulator sends this vehicle each exchange: a SensorFrame
  /// (motors interface, every control tick) or a VehicleFrame (setpoint
  /// interface, every state tick).
  using Frame = std::variant<msg::SensorFrame, msg::VehicleFrame>;
  static std::uint64_t tick_of(const Frame& f) {
    return std::visit([](const auto& m) { return m.tick(); }, f);
  }
  static double time_of(const Frame& f) {
    return std::visit([](const auto& m) { return m.time_s(); }, f);
  }
  bool setpoint_interface() const { return flies_setpoints(cfg_.vehicle.interface); }
  void on_frame(const Frame& f);  ///< DDS thread: inline, or queued for run()
  void handle(const Frame& f);    ///< dedupe, then step; serialised
  void step(const Frame& f);
  /// The answer to the frame of `tick` (re-sent unchanged for a repeated frame, `again`).
  void write_answer(std::uint64_t tick, bool again = false);
  void publish_state(std::uint64_t tick);
  /// Carries out the supervisor's actions; t_s: the step's simulated time
  /// (the actions of a received sample log none).
  void act(const std::vector<Action>& actions, double t_s);
  void take_sensors(const msg::SensorFrame& f);  ///< validated mocap, attitude, IMU

  int id_;
  const TeamConfig& cfg_;
  FlightStack stack_;
  /// Under mutex_, but for the constant topology read without it.
  Supervisor sup_;
  dds::Participant& participant_;

  std::unique_ptr<dds::AliveToken> alive_;
  std::unique_ptr<dds::Writer<msg::MotorCommand, msg::MotorCommandPubSubType>> command_;
  std::unique_ptr<dds::Writer<msg::SetpointCommand, msg::SetpointCommandPubSubType>> setpoint_;
  std::unique_ptr<dds::Writer<msg::AgentState, msg::AgentStatePubSubType>> state_;
  std::unique_ptr<dds::Reader<msg::SensorFrame, msg::SensorFramePubSubType>> sensors_;
  std::unique_ptr<dds::Reader<msg::VehicleFrame, msg::VehicleFramePubSubType>> vehicle_;
  std::unique_ptr<dds::Reader<msg::MissionCommand, msg::MissionCommandPubSubType>> mission_;
  /// In-neighbours' states, and those of the leaders not among them.
  std::vector<std::unique_ptr<dds::Reader<msg::AgentState, msg::AgentStatePubSubType>>> neighbors_,
      leaders_;
  std::vector<std::unique_ptr<dds::AliveWatch>> watches_;  ///< their liveliness
  std::unique_ptr<dds::AliveWatch> sim_alive_;
  std::unique_ptr<Px4Link> px4_;  ///< px4 interface: instead of setpoint_ and vehicle_

  std::mutex step_mutex_;  ///< one frame at a time, whichever thread takes it
  FrameOrder order_;       ///< step thread (step_mutex_)
  std::atomic<std::uint64_t> frames_seen_{0};
  bool running_ = false;  ///< under mutex_
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Frame> frames_;  ///< under mutex_
  MotorCommand last_cmd_{};
  vehicle::VehicleSetpoint last_setpoint_{};
  const std::atomic<bool>* stop_ = nullptr;
  msg::AgentState state_msg_;

  SensorGate sensor_gate_;  ///< step thread (step_mutex_)
  double link_cut_at_s_;    ///< AgentNodeOptions::link_cut_at_s
  ImuSample last_imu_{};
};

}  // namespace continuum::agent
