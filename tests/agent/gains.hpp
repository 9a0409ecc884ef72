// The flight stack's tighter cascade ("FF" in docs/simulation.md §6): velocity
// and acceleration feed-forward plus nominal drag compensation, so only the
// mocap latency is left to track out. The defaults are ArduCopter's stock PSC
// gains (the paper's vehicle), which lag in proportion to speed.
#pragma once

#include "continuum/control_params.hpp"

namespace continuum::test {

inline ControlParams with_feed_forward_gains(ControlParams p) {
  p.position.kp_xy_1_s = 1.2;
  p.velocity.kp_xy_1_s = 3.0;
  p.velocity.kd_xy = 0.0;
  p.velocity.drag_compensation = true;
  return p;
}

}  // namespace continuum::test
