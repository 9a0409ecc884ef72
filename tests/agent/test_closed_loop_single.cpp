// One vehicle, the paper's single-vehicle characterisation (config/single_square.yaml:
// a 1 m square at v_max 0.5 m/s), flown by the flight stack on the simulator.
#include <gtest/gtest.h>

#include <cstdio>
#include <vector>

#include "closed_loop.hpp"
#include "gains.hpp"

using namespace continuum;
using agent::eval::ClosedLoop;
using agent::eval::DeviationStats;

namespace {

TeamConfig square(EstimatorKind est = EstimatorKind::kDerivativeFilter) {
  TeamConfig cfg =
      load_team_config(std::string(CONTINUUM_SOURCE_DIR) + "/config/single_square.yaml");
  cfg.control.estimator = est;
  // These bounds are the controller's in still air; the calibrated indoor
  // turbulence (the simulator's default) is the paper-table bench's business.
  cfg.sim.turbulence.sigma_m_s = Vec3::Zero();
  return cfg;
}

// Every mode of a whole flight, in order.
const std::vector<FlightMode> kFullFlight = {FlightMode::kIdle, FlightMode::kTakeoff,
                                             FlightMode::kHold, FlightMode::kMission,
                                             FlightMode::kLand, FlightMode::kLanded};

struct Flight {
  std::vector<FlightMode> modes;  // every mode entered, in order
  DeviationStats hover;           // |r - r_d| over the 2 s before t0 (mission, holding the start)
  DeviationStats mission;         // horizontal |r - r_d| while the plan runs
  double max_altitude_m = 0.0;
  bool complete = false;
  bool crashed = false;
  double end_z_m = 0.0;
};

// Take off at 0.5 s, Sync the mission in hold with t0 two seconds later, fly
// the plan, land automatically.
Flight fly(const TeamConfig& cfg) {
  ClosedLoop cl(cfg);
  agent::FlightStack& s = cl.stack(1);
  const double dur = s.guidance().plan_duration_s();
  Flight f;
  f.modes.push_back(s.mode());
  double t0 = -1.0;
  cl.run_until(
      60.0, [&] { return s.mission_complete(); },
      [&] {
        const double t = cl.time_s();
        if (s.mode() != f.modes.back()) f.modes.push_back(s.mode());
        if (t >= 0.5 && s.mode() == FlightMode::kIdle) s.takeoff();
        if (t0 < 0 && s.mode() == FlightMode::kHold) {
          t0 = t + 2.0;
          s.start_mission(t0);
        }
        const agent::AgentStatus& st = s.status();
        const sim::VehicleTruth& tr = cl.world().truth(1);
        f.max_altitude_m = std::max(f.max_altitude_m, tr.position_m.z());
        const Vec3 e = tr.position_m - st.desired_position_m;
        if (st.mode == FlightMode::kMission && st.plan_time_s < 0.0) f.hover.add(e.norm());
        if (st.mode == FlightMode::kMission && st.plan_time_s >= 0.0 && st.plan_time_s <= dur)
          f.mission.add(e.head<2>().norm());
      });
  f.complete = s.mission_complete();
  f.crashed = cl.world().truth(1).crashed;
  f.end_z_m = cl.world().truth(1).position_m.z();
  return f;
}

}  // namespace

TEST(ClosedLoopSingle, TakeoffHoverSquareLand) {
  const Flight f = fly(square());
  std::printf("derivative_filter: hover mean %.2f max %.2f cm; square mean %.2f max %.2f cm\n",
              100 * f.hover.mean_m(), 100 * f.hover.max_m, 100 * f.mission.mean_m(),
              100 * f.mission.max_m);
  EXPECT_EQ(f.modes, kFullFlight);
  EXPECT_TRUE(f.complete);
  EXPECT_FALSE(f.crashed);
  EXPECT_NEAR(f.max_altitude_m, 1.5, 0.05);
  EXPECT_LT(f.end_z_m, 0.01);
  ASSERT_GT(f.hover.n, 0u);
  ASSERT_GT(f.mission.n, 0u);
  // The default cascade (ArduCopter's) lags in proportion to speed, so still
  // air leaves most of the paper's speed-row error (7.9 cm mean / 22.7 cm max
  // at 0.5 m/s) and little of its hover error (4.8 cm, a disturbance).
  EXPECT_LT(f.hover.mean_m(), 0.025);
  EXPECT_LT(f.mission.mean_m(), 0.09);
  EXPECT_LT(f.mission.max_m, 0.18);
  // The tighter cascade, in the same air, beats the paper's real flights widely.
  TeamConfig ff = square();
  ff.control = test::with_feed_forward_gains(ff.control);
  const Flight t = fly(ff);
  std::printf("FF gains: hover mean %.2f max %.2f cm; square mean %.2f max %.2f cm\n",
              100 * t.hover.mean_m(), 100 * t.hover.max_m, 100 * t.mission.mean_m(),
              100 * t.mission.max_m);
  EXPECT_TRUE(t.complete);
  EXPECT_LT(t.hover.mean_m(), 0.015);
  EXPECT_LT(t.mission.mean_m(), 0.04);
  EXPECT_LT(t.mission.max_m, 0.08);
}

// Latency compensation pays once feed-forward has removed the lag; with the
// default cascade the stale position's lead offsets part of the drag lag, and
// compensating it costs at speed (docs/simulation.md §6).
TEST(ClosedLoopSingle, LatencyCompensationTracksTheSquareCloser) {
  auto ff = [](EstimatorKind e) {
    TeamConfig c = square(e);
    c.control = test::with_feed_forward_gains(c.control);
    return c;
  };
  const Flight df = fly(ff(EstimatorKind::kDerivativeFilter));
  const Flight lc = fly(ff(EstimatorKind::kLatencyCompensated));
  std::printf("latency_compensated: square mean %.2f max %.2f cm (derivative_filter %.2f / %.2f)\n",
              100 * lc.mission.mean_m(), 100 * lc.mission.max_m, 100 * df.mission.mean_m(),
              100 * df.mission.max_m);
  EXPECT_TRUE(lc.complete);
  EXPECT_LT(lc.mission.mean_m(), 0.8 * df.mission.mean_m());
  EXPECT_LT(lc.mission.max_m, 0.8 * df.mission.max_m);
  const Flight df_default = fly(square(EstimatorKind::kDerivativeFilter));
  const Flight lc_default = fly(square(EstimatorKind::kLatencyCompensated));
  std::printf("default gains: latency_compensated mean %.2f cm, derivative_filter %.2f cm\n",
              100 * lc_default.mission.mean_m(), 100 * df_default.mission.mean_m());
  EXPECT_GT(lc_default.mission.mean_m(), df_default.mission.mean_m());
}

TEST(ClosedLoopSingle, FailsafeDescendsLevelAndLands) {
  const TeamConfig cfg = square();
  ClosedLoop cl(cfg);
  agent::FlightStack& s = cl.stack(1);
  // Commanded before the first fix (it arrives 40 ms after t = 0): the
  // take-off waits for it with the motors off.
  s.takeoff();
  cl.run_until(0.03);
  EXPECT_EQ(s.mode(), FlightMode::kTakeoff);
  for (double w : cl.world().truth(1).motor_speed_rad_s) EXPECT_EQ(w, 0.0);
  ASSERT_TRUE(cl.run_until(20.0, [&] { return s.mode() == FlightMode::kHold; }));
  cl.run_until(cl.time_s() + 1.0);
  s.failsafe();
  const double t_fs = cl.time_s(), z_fs = cl.world().truth(1).position_m.z();
  double max_tilt = 0.0, t_ground = -1.0;
  ASSERT_TRUE(cl.run_until(
      t_fs + 30.0, [&] { return s.mode() == FlightMode::kLanded; },
      [&] {
        const sim::VehicleTruth& tr = cl.world().truth(1);
        max_tilt = std::max(max_tilt, std::acos((tr.attitude * Vec3::UnitZ()).z()));
        if (t_ground < 0 && tr.on_ground) t_ground = cl.time_s();
      }));
  const double rate = z_fs / (t_ground - t_fs);
  std::printf("failsafe: mean descent %.3f m/s, max tilt %.2f deg\n", rate, max_tilt * 57.2958);
  EXPECT_NEAR(rate, cfg.control.failsafe_descent_m_s, 0.05);
  EXPECT_LT(max_tilt, 0.05);
  EXPECT_FALSE(cl.world().truth(1).crashed);
  EXPECT_FALSE(s.mission_complete());  // landed, but not after the plan
}

TEST(ClosedLoopSingle, LostMocapSamplesAreCountedAndBridged) {
  TeamConfig cfg = square();
  cfg.sim.mocap.loss_probability = 0.1;
  cfg.sim.mocap.p_good_to_bad = 0.02;  // and bursts of a few samples
  cfg.sim.mocap.p_bad_to_good = 0.3;
  const Flight f = fly(cfg);
  EXPECT_TRUE(f.complete);
  EXPECT_LT(f.mission.max_m, 0.18);  // the clean flight's bound: bridged, not flown blind
  ClosedLoop cl(cfg);
  agent::FlightStack& s = cl.stack(1);
  cl.run_until(10.0);
  // Every lost sample belongs to some gap; bursts make fewer gaps than losses.
  const std::uint64_t lost = cl.world().sensors(1).mocap_lost_total;
  EXPECT_GT(s.status().mocap_gaps, 0u);
  EXPECT_LE(s.status().mocap_gaps, lost);
}

TEST(ClosedLoopSingle, RejectsCommandsThatDoNotFitTheMode) {
  ClosedLoop cl(square());
  agent::FlightStack& s = cl.stack(1);
  cl.run_until(0.2);
  s.land();
  s.failsafe();
  EXPECT_EQ(s.status().rejected_commands, 2u);
  EXPECT_EQ(s.mode(), FlightMode::kIdle);
  for (double u : cl.world().truth(1).motor_speed_rad_s) EXPECT_EQ(u, 0.0);
}

// The setpoint interface: the same flight stack decides at the state rate on
// the autopilot's odometry, the same autopilot flies at the control rate in
// the simulator. The setpoint is held for a state period (as PX4 holds a
// TrajectorySetpoint), so the tracking error grows a little, by at most the
// distance flown in one period.
TEST(ClosedLoopSingle, SetpointInterfaceFliesTheSquareAsTheMotorsInterfaceDoes) {
  const Flight motors = fly(square());
  TeamConfig cfg = square();
  cfg.vehicle.interface = VehicleInterface::kSetpoint;
  const Flight sp = fly(cfg);
  std::printf(
      "setpoint interface: hover mean %.2f cm; square mean %.2f max %.2f cm (motors %.2f / "
      "%.2f / %.2f)\n",
      100 * sp.hover.mean_m(), 100 * sp.mission.mean_m(), 100 * sp.mission.max_m,
      100 * motors.hover.mean_m(), 100 * motors.mission.mean_m(), 100 * motors.mission.max_m);
  EXPECT_EQ(sp.modes, kFullFlight);
  EXPECT_TRUE(sp.complete);
  EXPECT_FALSE(sp.crashed);
  EXPECT_LT(sp.end_z_m, 0.01);
  const double period_m = 0.5 / 60.0;  // v_max times one state period
  EXPECT_LT(sp.hover.mean_m(), motors.hover.mean_m() + 0.01);
  EXPECT_LT(sp.mission.mean_m(), motors.mission.mean_m() + period_m);
  EXPECT_LT(sp.mission.max_m, motors.mission.max_m + 2 * period_m);
}
