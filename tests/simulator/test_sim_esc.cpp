// The ESCs' signal-loss rule (EscWatchdog), with fabricated times, and what it
// does to a hovering vehicle of the world.
#include <gtest/gtest.h>

#include <limits>
#include <stdexcept>

#include "continuum/sim/esc_watchdog.hpp"
#include "continuum/sim/world.hpp"

namespace continuum::sim {
namespace {

MotorCommand all(double u) { return MotorCommand{{u, u, u, u}}; }

TEST(EscWatchdog, DrivesTheLatestCommandUntilTheTimeout) {
  EscWatchdog esc(0.5);
  // Nothing received yet: motors off, and no signal to lose.
  EXPECT_EQ(esc.output(3.0).throttle, all(0.0).throttle);
  EXPECT_FALSE(esc.signal_lost(3.0));
  EXPECT_DOUBLE_EQ(esc.silence_s(3.0), 0.0);

  esc.receive(all(0.6), 10.0);
  esc.receive(all(0.7), 10.0025);
  EXPECT_EQ(esc.output(10.0025).throttle, all(0.7).throttle);
  EXPECT_EQ(esc.output(10.5025).throttle, all(0.7).throttle);  // exactly the timeout: still driven
  EXPECT_FALSE(esc.signal_lost(10.5025));
  EXPECT_NEAR(esc.silence_s(10.4), 0.3975, 1e-12);
  EXPECT_EQ(esc.output(10.503).throttle, all(0.0).throttle);
  EXPECT_TRUE(esc.signal_lost(10.503));

  // A command coming back drives the motors again at once.
  esc.receive(all(0.65), 12.0);
  EXPECT_FALSE(esc.signal_lost(12.0));
  EXPECT_EQ(esc.output(12.1).throttle, all(0.65).throttle);
}

TEST(EscWatchdog, RejectsATimeoutThatIsNotAPositiveTime) {
  EXPECT_THROW(EscWatchdog(0.0), std::invalid_argument);
  EXPECT_THROW(EscWatchdog(-1.0), std::invalid_argument);
  EXPECT_THROW(EscWatchdog(std::numeric_limits<double>::quiet_NaN()), std::invalid_argument);
}

// A hovering vehicle whose commands stop: it hovers through the timeout on its
// last command, then its motors spin down and it falls where it was.
TEST(EscWatchdog, AVehicleWhoseCommandsStopFallsWhereItWas) {
  SimulationParams p;
  p.turbulence.sigma_m_s = Vec3::Zero();  // still air: any sideways motion would be the rule's
  World w(p, {{1, Vec3(0.0, 0.0, 10.0)}});
  EscWatchdog esc(0.5);
  const MotorCommand hover = all(hover_throttle(p.vehicle, p.gravity_m_s2));
  while (w.time_s() < 1.0) {
    esc.receive(hover, w.time_s());
    w.set_command(1, esc.output(w.time_s()));
    w.step();
  }
  const double silent_from = w.time_s();
  const double vz0_m_s = w.truth(1).velocity_m_s.z();
  while (w.time_s() < silent_from + 0.5) {
    w.set_command(1, esc.output(w.time_s()));
    w.step();
  }
  // Within the timeout the last command still flies it: thrust is the
  // weight, so only drag acts on the sink left from the spin-up.
  EXPECT_GT(w.truth(1).motor_speed_rad_s[0],
            0.99 * hover.throttle[0] * p.vehicle.motor_max_speed_rad_s);
  EXPECT_GE(w.truth(1).velocity_m_s.z(), vz0_m_s);
  while (w.time_s() < silent_from + 1.0) {
    w.set_command(1, esc.output(w.time_s()));
    w.step();
  }
  EXPECT_TRUE(esc.signal_lost(w.time_s()));
  EXPECT_LT(w.truth(1).motor_speed_rad_s[0], 0.01 * p.vehicle.motor_max_speed_rad_s);
  // Falling: about g times the 0.5 s since the motors spun down (less drag).
  EXPECT_LT(w.truth(1).velocity_m_s.z(), vz0_m_s - 3.5);
  EXPECT_LT(w.truth(1).position_m.head<2>().norm(), 1e-6);
}

}  // namespace
}  // namespace continuum::sim
