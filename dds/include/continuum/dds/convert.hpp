// Conversions between generated DDS message types and the core value types.
#pragma once

#include "continuum.h"
#include "continuum/sample_check.hpp"
#include "continuum/types.hpp"

namespace continuum::dds {

msg::Vec3 to_msg(const Vec3& v);
Vec3 from_msg(const msg::Vec3& v);
msg::Quat to_msg(const Quat& q);
Quat from_msg(const msg::Quat& q);
msg::Mocap to_msg(const MocapSample& m);
MocapSample from_msg(const msg::Mocap& m);

/// The IMU and attitude parts of a sensor frame.
ImuSample imu_from_msg(const msg::SensorFrame& f);
AttitudeEstimate attitude_from_msg(const msg::SensorFrame& f);

msg::MotorCommand to_msg(std::uint64_t tick, const MotorCommand& c);

/// What sample validation (check_state) judges of a teammate's AgentState.
StateSample state_sample_from_msg(const msg::AgentState& s);
MotorCommand from_msg(const msg::MotorCommand& c);

}  // namespace continuum::dds
