// The teammates' states a lockstep step waits for (its in-neighbours and the
// other leaders) and the order in which they are handed on: by tick, so that
// no rule of a lockstep run (the setpoint, the lost-leader rule, the guard)
// depends on when the wall clock delivered a sample. The node feeds it what
// DDS delivers (states, liveliness tokens, with wall times in s) and waits on
// ready() for at most the neighbour wait.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <vector>

#include "continuum/peer_health.hpp"

namespace continuum::agent {

class StateSync {
 public:
  struct Heard {
    int id = 0;
    std::uint64_t tick = 0;  ///< the sender's state tick
    double stamp_s = 0.0;    ///< simulated time of the state
    Eigen::VectorXd position_m;
  };

  /// confirm_s: how long a lost liveliness token must stay lost before its
  /// teammate is taken for dead (HealthLimits::confirm_s).
  explicit StateSync(double confirm_s) : confirm_s_(confirm_s) {}

  /// Teammate j's state of every state tick is a lockstep input.
  void await(int j) { awaited_.insert(j); }
  const std::set<int>& awaited() const { return awaited_; }

  /// j's state of `tick` arrived: j is alive, whatever was thought before.
  void heard(int j, std::uint64_t tick, double stamp_s, const Eigen::VectorXd& position_m);
  void token_lost(int j, double now_s);
  void token_regained(int j);

  /// Every awaited teammate not taken for dead has sent its state of
  /// up_to_tick or a later one. A token lost for confirm_s at now_s takes its
  /// teammate for dead here.
  bool ready(std::uint64_t up_to_tick, double now_s);
  /// The wait ran out: the teammates still missing up_to_tick are taken for
  /// dead until heard again (a teammate that will never answer must not
  /// slow the team at every tick). Returns them.
  std::vector<int> give_up(std::uint64_t up_to_tick);
  bool dead(int j) const { return dead_.count(j) > 0; }

  /// Removes and returns the states heard, in arrival order per teammate: up
  /// to up_to_tick (lockstep), or all of them (std::nullopt, real time).
  std::vector<Heard> release(std::optional<std::uint64_t> up_to_tick);

 private:
  double confirm_s_;
  std::set<int> awaited_;
  std::map<int, std::uint64_t> newest_tick_;
  std::map<int, std::vector<Heard>> queue_;
  std::map<int, TokenHealth> tokens_;
  std::set<int> dead_;
};

}  // namespace continuum::agent
