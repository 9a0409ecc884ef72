// The flight stack's take-off into a pending mission, on fabricated odometry
// (setpoint interface, no simulator): the plan starts at its start time for
// every vehicle whose climb is over, however far a steady wind holds it from
// its hold point; without a pending mission the hold tolerance decides.
#include <gtest/gtest.h>

#include <string>

#include "continuum/agent/flight_stack.hpp"

using namespace continuum;
using agent::FlightStack;

namespace {

TeamConfig five() {
  TeamConfig cfg = load_team_config(std::string(CONTINUUM_SOURCE_DIR) + "/config/five_agent.yaml");
  cfg.vehicle.interface = VehicleInterface::kSetpoint;
  return cfg;
}

vehicle::Odometry at(double t_s, const Vec3& p) {
  vehicle::Odometry o;
  o.stamp_s = t_s;
  o.valid = true;
  o.position_m = p;
  o.last_fix_stamp_s = t_s;
  o.armed = true;
  return o;
}

constexpr double kPeriod_s = 1.0 / 60.0;

// A vehicle whose odometry follows the take-off setpoint up but stands
// `offset_m` beside it (the wind's hover error) from the moment the climb
// starts, one state period at a time.
class Vehicle {
 public:
  Vehicle(FlightStack& s, const Eigen::VectorXd& r0_m, const Vec3& offset_m)
      : s_(s), p_(r0_m(0), r0_m(1), 0.0), offset_m_(offset_m) {}
  void fly_until(double t_s) {
    for (; t_ < t_s; ++k_, t_ = static_cast<double>(k_) * kPeriod_s) {
      const vehicle::VehicleSetpoint sp = s_.update(t_, at(t_, p_));
      if (sp.armed && s_.mode() == FlightMode::kTakeoff) p_ = sp.position_m + offset_m_;
    }
  }

 private:
  FlightStack& s_;
  Vec3 p_;
  Vec3 offset_m_;
  long k_ = 0;
  double t_ = 0.0;
};

}  // namespace

TEST(FlightStackTakeoff, PendingMissionStartsOnTimeBeyondTheHoldTolerance) {
  const TeamConfig cfg = five();
  const int id = cfg.follower_ids().front();
  FlightStack s(id, cfg);
  // Held 1.5 tolerances beside the hold point: the climb (5.6 s) ends long
  // before t0, but the vehicle never settles.
  Vehicle v(s, cfg.agent(id).position_m, Vec3(1.5 * cfg.control.hold_tolerance_m, 0.0, 0.0));
  constexpr double kT0 = 7.125;
  s.start_mission(kT0);
  s.takeoff();
  v.fly_until(kT0 - 0.1);
  EXPECT_EQ(s.mode(), FlightMode::kTakeoff);  // before t0 the tolerance still holds it
  v.fly_until(kT0 + 0.5);
  ASSERT_EQ(s.mode(), FlightMode::kMission);
  // Its plan time is the team's: the mission began at t0, not when it settled.
  EXPECT_NEAR(s.status().plan_time_s, 0.5, 2.0 * kPeriod_s);
  const Vec3 r_ht = s.guidance().global(s.status().plan_time_s).position_m;
  EXPECT_NEAR((s.status().global_desired_m - r_ht).norm(), 0.0, 1e-12);
}

TEST(FlightStackTakeoff, WithoutAPendingMissionTheToleranceDecidesTheHold) {
  const TeamConfig cfg = five();
  const int id = cfg.leader_ids().front();
  {
    FlightStack s(id, cfg);
    Vehicle v(s, cfg.agent(id).position_m, Vec3(1.5 * cfg.control.hold_tolerance_m, 0.0, 0.0));
    s.takeoff();
    v.fly_until(20.0);
    EXPECT_EQ(s.mode(), FlightMode::kTakeoff);
  }
  {
    FlightStack s(id, cfg);
    Vehicle v(s, cfg.agent(id).position_m, Vec3(0.5 * cfg.control.hold_tolerance_m, 0.0, 0.0));
    s.takeoff();
    v.fly_until(20.0);
    EXPECT_EQ(s.mode(), FlightMode::kHold);
  }
}

TEST(FlightStackTakeoff, SettledVehicleGoesOnToThePendingMissionAtTheClimbsEnd) {
  const TeamConfig cfg = five();
  const int id = cfg.leader_ids().front();
  FlightStack s(id, cfg);
  Vehicle v(s, cfg.agent(id).position_m, Vec3::Zero());
  constexpr double kT0 = 9.0;
  s.start_mission(kT0);
  s.takeoff();
  v.fly_until(6.5);
  EXPECT_EQ(s.mode(), FlightMode::kMission);  // before t0: the plan's start point, at rest
  EXPECT_LT(s.status().plan_time_s, 0.0);
  v.fly_until(kT0 + 1.0);
  EXPECT_NEAR(s.status().plan_time_s, 1.0, 2.0 * kPeriod_s);
}
