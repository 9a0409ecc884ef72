// One agent's PX4 vehicle over PX4's uXRCE-DDS topics (vehicle.interface =
// px4, docs/px4.md): the setpoint interface's exchange in PX4's types, frames
// and QoS. It reads VehicleOdometry (handed to the node as the setpoint
// interface's VehicleFrame, in ENU), VehicleStatus and VehicleCommandAck, and
// answers each frame with PX4's proof-of-life OffboardControlMode and a
// TrajectorySetpoint (NED) stamped with the frame's stamp, after the
// VehicleCommands of agent::Offboard, whose rules these are.
//
// Topics (docs/topics.md), <ns> from vehicle.px4 (none for instance 0):
//   writes rt/[<ns>/]fmu/in/offboard_control_mode, trajectory_setpoint, vehicle_command  kPx4In
//   reads  rt/[<ns>/]fmu/out/vehicle_odometry, vehicle_status[_v1], vehicle_command_ack kPx4Out
#pragma once

#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "continuum.h"
#include "continuum/config.hpp"
#include "continuum/dds/dds.hpp"
#include "continuum/vehicle/autopilot.hpp"

namespace continuum::agent {

class Px4Link {
 public:
  /// Called in Fast DDS's receive thread for every odometry sample.
  using OnFrame = std::function<void(const msg::VehicleFrame&)>;
  virtual ~Px4Link() = default;
  virtual int matched() const = 0;  ///< matched odometry writers
  /// The answer to the frame of `tick` at t_s: the offboard protocol's
  /// commands of this turn, then the stream; `again`: the same frame came
  /// again (the simulator re-sent it): the stream only, unchanged.
  virtual void answer(std::uint64_t tick, double t_s, const vehicle::VehicleSetpoint& sp,
                      bool again) = 0;
  /// A turn of the agent's loop at wall_s: in real time the odometry-loss
  /// rule; says on stderr, once, why the protocol failed. True once it has.
  virtual bool down(double wall_s) = 0;
  virtual bool failed() const = 0;
  /// On the agent's own failsafe (it stops flying): ask PX4 to land.
  virtual void land(double t_s) = 0;
};

/// The link of vehicle.px4.messages's layout for agent `id`.
std::unique_ptr<Px4Link> make_px4_link(dds::Participant& p, int id, const TeamConfig& cfg,
                                       TimeMode mode, Px4Link::OnFrame on_frame);

}  // namespace continuum::agent
