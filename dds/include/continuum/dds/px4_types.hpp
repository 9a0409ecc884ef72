// PX4's uXRCE-DDS surface as DDS entities (vehicle.interface = px4,
// docs/px4.md, docs/topics.md): one Layout per supported PX4 release
// (idl/px4/, vehicle.px4.messages) with its C++ types, their type support
// registered under PX4's own type names (px4_msgs::msg::dds_::<Name>_, the
// string Fast DDS matches on), the layout's versioned topic suffixes, and the
// topic names of one vehicle's namespace.
#pragma once

#include <string>

#include "px4/v1_14PubSubTypes.h"
#include "px4/v1_15PubSubTypes.h"
#include "px4/v1_16PubSubTypes.h"

namespace continuum::dds::px4 {

inline constexpr char kOffboardControlMode[] = "px4_msgs::msg::dds_::OffboardControlMode_";
inline constexpr char kTrajectorySetpoint[] = "px4_msgs::msg::dds_::TrajectorySetpoint_";
inline constexpr char kVehicleCommand[] = "px4_msgs::msg::dds_::VehicleCommand_";
inline constexpr char kVehicleCommandAck[] = "px4_msgs::msg::dds_::VehicleCommandAck_";
inline constexpr char kVehicleOdometry[] = "px4_msgs::msg::dds_::VehicleOdometry_";
inline constexpr char kVehicleStatus[] = "px4_msgs::msg::dds_::VehicleStatus_";

/// A generated type support under PX4's type name instead of its own
/// (px4_v1_15::px4_msgs::...): what a PX4 peer expects to match.
template <class Base, const char* Name>
struct Named : Base {
  Named() { this->setName(Name); }
};

#define CONTINUUM_PX4_LAYOUT(NS)                                                            \
  using OffboardControlMode = NS::px4_msgs::msg::dds_::OffboardControlMode_;                \
  using TrajectorySetpoint = NS::px4_msgs::msg::dds_::TrajectorySetpoint_;                  \
  using VehicleCommand = NS::px4_msgs::msg::dds_::VehicleCommand_;                          \
  using VehicleCommandAck = NS::px4_msgs::msg::dds_::VehicleCommandAck_;                    \
  using VehicleOdometry = NS::px4_msgs::msg::dds_::VehicleOdometry_;                        \
  using VehicleStatus = NS::px4_msgs::msg::dds_::VehicleStatus_;                            \
  using OffboardControlModeType =                                                           \
      Named<NS::px4_msgs::msg::dds_::OffboardControlMode_PubSubType, kOffboardControlMode>; \
  using TrajectorySetpointType =                                                            \
      Named<NS::px4_msgs::msg::dds_::TrajectorySetpoint_PubSubType, kTrajectorySetpoint>;   \
  using VehicleCommandType =                                                                \
      Named<NS::px4_msgs::msg::dds_::VehicleCommand_PubSubType, kVehicleCommand>;           \
  using VehicleCommandAckType =                                                             \
      Named<NS::px4_msgs::msg::dds_::VehicleCommandAck_PubSubType, kVehicleCommandAck>;     \
  using VehicleOdometryType =                                                               \
      Named<NS::px4_msgs::msg::dds_::VehicleOdometry_PubSubType, kVehicleOdometry>;         \
  using VehicleStatusType =                                                                 \
      Named<NS::px4_msgs::msg::dds_::VehicleStatus_PubSubType, kVehicleStatus>;

/// PX4 v1.14: OffboardControlMode with `actuator`, VehicleCommand's
/// source_component a uint8; no versioned topics.
struct V1_14 {
  CONTINUUM_PX4_LAYOUT(px4_v1_14)
  static constexpr const char* kStatusSuffix = "";
  static void direct_control_off(OffboardControlMode& m) { m.actuator(false); }
};
/// PX4 v1.15: thrust_and_torque and direct_actuator, source_component a uint16.
struct V1_15 {
  CONTINUUM_PX4_LAYOUT(px4_v1_15)
  static constexpr const char* kStatusSuffix = "";
  static void direct_control_off(OffboardControlMode& m) {
    m.thrust_and_torque(false);
    m.direct_actuator(false);
  }
};
/// PX4 v1.16: v1.15's layouts; VehicleStatus is message version 1, on vehicle_status_v1.
struct V1_16 {
  CONTINUUM_PX4_LAYOUT(px4_v1_16)
  static constexpr const char* kStatusSuffix = "_v1";
  static void direct_control_off(OffboardControlMode& m) {
    m.thrust_and_torque(false);
    m.direct_actuator(false);
  }
};

#undef CONTINUUM_PX4_LAYOUT

/// One vehicle's topics: rt/[<ns>/]fmu/in|out/<name>.
struct Topics {
  std::string prefix;  ///< "rt/fmu/" or "rt/<ns>/fmu/"
  std::string status_suffix;
  Topics(const std::string& ns, const char* status_suffix_)
      : prefix(ns.empty() ? "rt/fmu/" : "rt/" + ns + "/fmu/"), status_suffix(status_suffix_) {}
  std::string offboard_control_mode() const { return prefix + "in/offboard_control_mode"; }
  std::string trajectory_setpoint() const { return prefix + "in/trajectory_setpoint"; }
  std::string vehicle_command() const { return prefix + "in/vehicle_command"; }
  std::string vehicle_odometry() const { return prefix + "out/vehicle_odometry"; }
  std::string vehicle_status() const { return prefix + "out/vehicle_status" + status_suffix; }
  std::string vehicle_command_ack() const { return prefix + "out/vehicle_command_ack"; }
};

}  // namespace continuum::dds::px4
