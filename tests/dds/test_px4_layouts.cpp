// PX4's message layouts (idl/px4/): each registered under PX4's type name,
// the v1.14 / v1.15 differences on the wire, and the message conversions
// (node/px4_messages.hpp) of every layout.
#include <gtest/gtest.h>

#include <fastcdr/Cdr.h>
#include <fastcdr/FastBuffer.h>
#include <fastdds/rtps/common/SerializedPayload.h>

#include <cmath>
#include <string>

#include "continuum/dds/px4_types.hpp"
#include "continuum/node/px4_messages.hpp"

namespace continuum::dds::px4 {
namespace {

namespace vp = vehicle::px4;

template <class Type, class T>
std::uint32_t wire_size(const T& sample) {
  Type type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.m_typeSize);
  EXPECT_TRUE(type.serialize(const_cast<T*>(&sample), &payload));
  return payload.length;
}

template <class L>
void expect_px4_names() {
  EXPECT_EQ(std::string(typename L::OffboardControlModeType().getName()),
            "px4_msgs::msg::dds_::OffboardControlMode_");
  EXPECT_EQ(std::string(typename L::TrajectorySetpointType().getName()),
            "px4_msgs::msg::dds_::TrajectorySetpoint_");
  EXPECT_EQ(std::string(typename L::VehicleCommandType().getName()),
            "px4_msgs::msg::dds_::VehicleCommand_");
  EXPECT_EQ(std::string(typename L::VehicleCommandAckType().getName()),
            "px4_msgs::msg::dds_::VehicleCommandAck_");
  EXPECT_EQ(std::string(typename L::VehicleOdometryType().getName()),
            "px4_msgs::msg::dds_::VehicleOdometry_");
  EXPECT_EQ(std::string(typename L::VehicleStatusType().getName()),
            "px4_msgs::msg::dds_::VehicleStatus_");
}

TEST(Px4Layouts, EveryLayoutRegistersUnderPx4sTypeNames) {
  expect_px4_names<V1_14>();
  expect_px4_names<V1_15>();
  expect_px4_names<V1_16>();
}

TEST(Px4Layouts, OffboardControlModeLostActuatorForTwoFlagsInV115) {
  // 4 bytes of encapsulation, the uint64 stamp, then one byte per flag.
  EXPECT_EQ((wire_size<V1_14::OffboardControlModeType>(offboard_control_mode<V1_14>(1))),
            4u + 8 + 6);
  EXPECT_EQ((wire_size<V1_15::OffboardControlModeType>(offboard_control_mode<V1_15>(1))),
            4u + 8 + 7);
  const auto m14 = offboard_control_mode<V1_14>(123);
  EXPECT_TRUE(m14.position() && m14.velocity() && m14.acceleration());
  EXPECT_FALSE(m14.attitude() || m14.body_rate() || m14.actuator());
  const auto m15 = offboard_control_mode<V1_16>(123);
  EXPECT_EQ(m15.timestamp(), 123u);
  EXPECT_FALSE(m15.thrust_and_torque() || m15.direct_actuator());
}

TEST(Px4Layouts, VehicleCommandSourceComponentWidensInV115) {
  const vp::Command arm{vp::kCmdArmDisarm, 1.0f, 0.0f};
  const auto c14 = to_msg<V1_14::VehicleCommand>(arm, 5, 3, 3);
  const auto c15 = to_msg<V1_15::VehicleCommand>(arm, 5, 3, 3);
  // ... u8 target_system, u8 target_component, u8 source_system, then
  // source_component: u8 at 51 (v1.14) or u16 aligned to 52 (v1.15), then
  // confirmation and from_external.
  EXPECT_EQ((wire_size<V1_14::VehicleCommandType>(c14)), 4u + 54);
  EXPECT_EQ((wire_size<V1_15::VehicleCommandType>(c15)), 4u + 56);
  EXPECT_EQ(c14.command(), 400u);
  EXPECT_EQ(c14.target_system(), 3);
  EXPECT_EQ(c14.target_component(), 1);
  EXPECT_TRUE(c15.from_external());
  EXPECT_EQ(command_from_msg(c15), arm);
}

TEST(Px4Layouts, AckAndStatusConvertBothWays) {
  const auto a =
      to_msg<V1_15::VehicleCommandAck>(vp::Ack{vp::kCmdDoSetMode, vp::Result::kDenied}, 7, 2);
  EXPECT_EQ(a.result(), 2);
  EXPECT_EQ(a.target_system(), 2);
  EXPECT_EQ(ack_from_msg(a).result, vp::Result::kDenied);
  EXPECT_EQ(ack_from_msg(a).command, vp::kCmdDoSetMode);
  const auto s = to_msg<V1_14::VehicleStatus>(vp::Status{true, vp::kNavStateOffboard}, 9);
  EXPECT_EQ(s.arming_state(), 2);
  EXPECT_EQ(s.nav_state(), 14);
  EXPECT_TRUE(status_from_msg(s).armed);
  EXPECT_EQ(status_from_msg(s).nav_state, vp::kNavStateOffboard);
}

TEST(Px4Layouts, OdometryAndSetpointKeepTheirFields) {
  vp::Odometry o;
  o.timestamp_us = 10;
  o.timestamp_sample_us = 9;
  o.position = {1, 2, -3};
  o.q = {1, 0, 0, 0};
  V1_16::VehicleOdometry m;
  to_msg(o, m);
  EXPECT_EQ(m.pose_frame(), vp::kFrameNed);
  EXPECT_TRUE(std::isnan(m.velocity_variance()[0]));
  const vp::Odometry back = odometry_from_msg(m);
  EXPECT_EQ(back.position, o.position);
  EXPECT_EQ(back.timestamp_sample_us, 9u);
  vp::Setpoint sp;
  sp.timestamp_us = 77;
  sp.position = {1, 2, std::nanf("")};
  const auto t = to_msg<V1_14::TrajectorySetpoint>(sp);
  EXPECT_TRUE(std::isnan(t.jerk()[0]));
  EXPECT_EQ(setpoint_from_msg(t).timestamp_us, 77u);
  EXPECT_TRUE(std::isnan(setpoint_from_msg(t).position[2]));
}

TEST(Px4Layouts, TopicsOfANamespaceAndAVersionedStatus) {
  const Topics zero("", V1_15::kStatusSuffix);
  EXPECT_EQ(zero.trajectory_setpoint(), "rt/fmu/in/trajectory_setpoint");
  EXPECT_EQ(zero.vehicle_status(), "rt/fmu/out/vehicle_status");
  const Topics two("px4_2", V1_16::kStatusSuffix);
  EXPECT_EQ(two.offboard_control_mode(), "rt/px4_2/fmu/in/offboard_control_mode");
  EXPECT_EQ(two.vehicle_command(), "rt/px4_2/fmu/in/vehicle_command");
  EXPECT_EQ(two.vehicle_odometry(), "rt/px4_2/fmu/out/vehicle_odometry");
  EXPECT_EQ(two.vehicle_status(), "rt/px4_2/fmu/out/vehicle_status_v1");
  EXPECT_EQ(two.vehicle_command_ack(), "rt/px4_2/fmu/out/vehicle_command_ack");
}

}  // namespace
}  // namespace continuum::dds::px4
