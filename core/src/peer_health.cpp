#include "continuum/peer_health.hpp"

#include <algorithm>

namespace continuum {

HealthLimits health_limits(const FaultParams& f, TimeMode mode, double neighbor_wait_s) {
  HealthLimits l;
  l.lease_s = f.liveliness_lease_s;
  l.confirm_s = confirm_loss_s(f, mode);
  l.agent_hung_s = std::max(8.0 * l.lease_s, 2.0 * neighbor_wait_s);
  l.sim_silent_s = 4.0 * l.lease_s;
  l.sim_loss_exit_s = l.sim_silent_s + 1.5;
  l.monitor_silent_s = neighbor_wait_s;
  l.monitor_lag_s = 1.0;
  return l;
}

std::optional<double> SimulatorHealth::turn(double now_s, bool any_frame, bool done, bool matched) {
  const bool own_stall = now_s - last_turn_s_ > limits_.lease_s / 2;
  last_turn_s_ = now_s;
  if (!any_frame || done || own_stall) return std::nullopt;
  const double silent_s = now_s - last_frame_s_;
  const bool by_liveliness = token_.dead(now_s) && matched && silent_s > limits_.lease_s;
  if (by_liveliness || silent_s > limits_.sim_silent_s) return silent_s;
  return std::nullopt;
}

AgentsHealth::AgentsHealth(std::size_t vehicles, TimeMode mode, const HealthLimits& limits)
    : mode_(mode), limits_(limits), v_(vehicles) {
  for (auto& v : v_) v.token = TokenHealth(limits.confirm_s);
}

void AgentsHealth::start(double t_s) {
  for (auto& v : v_) v.last_answer_s = t_s;
}

void AgentsHealth::tick_sent(std::uint64_t tick, double t_s) {
  current_tick_ = tick;
  tick_sent_s_ = t_s;
}

void AgentsHealth::answered(std::size_t i, std::uint64_t tick, double t_s) {
  v_[i].tick = tick;
  v_[i].last_answer_s = t_s;
}

bool AgentsHealth::others_heard(std::size_t i, double now_s) const {
  if (v_.size() == 1) return true;
  for (std::size_t k = 0; k < v_.size(); ++k) {
    const Vehicle& o = v_[k];
    if (k == i || o.lost) continue;
    if (mode_ == TimeMode::kRealtime ? now_s - o.last_answer_s < limits_.lease_s
                                     : o.tick == current_tick_)
      return true;
  }
  return false;
}

bool AgentsHealth::exited(std::size_t i) {
  if (v_[i].lost || v_[i].done) return false;
  v_[i].lost = true;
  return true;
}

std::vector<AgentsHealth::Lost> AgentsHealth::check(double now_s) {
  std::vector<Lost> out;
  for (std::size_t i = 0; i < v_.size(); ++i) {
    Vehicle& v = v_[i];
    if (v.lost || v.done || v.tick == current_tick_) continue;
    // In lockstep the clock starts with this tick's frames: while the
    // simulator itself waited for a dead teammate nobody could answer.
    const double since_s =
        mode_ == TimeMode::kRealtime ? v.last_answer_s : std::max(v.last_answer_s, tick_sent_s_);
    const double silent_s = now_s - since_s;
    const bool by_liveliness =
        v.token.dead(now_s) && silent_s >= limits_.lease_s && others_heard(i, now_s);
    if (by_liveliness || silent_s > limits_.agent_hung_s) {
      v.lost = true;
      out.push_back({i, by_liveliness ? Loss::kLiveliness : Loss::kHung, silent_s});
    }
  }
  return out;
}

}  // namespace continuum
