#include "continuum/sim/lockstep_round.hpp"

#include <stdexcept>

namespace continuum::sim {

LockstepRound::LockstepRound(std::size_t vehicles, TimeMode mode, const HealthLimits& limits,
                             double timeout_s)
    : health_(vehicles, mode, limits), mode_(mode), timeout_s_(timeout_s), done_(vehicles, false) {
  if (!(timeout_s > 0.0))
    throw std::invalid_argument("lockstep round: the timeout must be a positive time");
}

void LockstepRound::start(double t_s) {
  health_.start(t_s);
  started_ = true;
}

void LockstepRound::begin(std::uint64_t tick) {
  tick_ = tick;
  answers_ = 0;
}

void LockstepRound::sent(double t_s) {
  health_.tick_sent(tick_, t_s);
  sent_s_ = quiet_since_s_ = t_s;
}

bool LockstepRound::answer(std::size_t i, std::uint64_t tick, bool flight_done, double t_s) {
  if (tick != tick_ || health_.answered_tick(i, tick) || health_.lost(i)) return false;
  health_.answered(i, tick, t_s);
  done_[i] = flight_done;
  if (flight_done) health_.done(i);
  ++answers_;
  quiet_since_s_ = t_s;
  return true;
}

bool LockstepRound::exited(std::size_t i, double now_s) {
  if (!health_.exited(i)) return false;
  exited_.push_back({i, AgentsHealth::Loss::kExited, now_s - sent_s_});
  return true;
}

std::vector<AgentsHealth::Lost> LockstepRound::check(double now_s) {
  std::vector<AgentsHealth::Lost> out = std::move(exited_);
  exited_.clear();
  for (const auto& l : health_.check(now_s)) out.push_back(l);
  return out;
}

bool LockstepRound::token(std::size_t i, bool alive, double t_s) {
  if (alive || health_.lost(i) || done_[i] || !started_ || wall_rules_off()) {
    health_.token_regained(i);
    return false;
  }
  health_.token_lost(i, t_s);
  return true;
}

bool LockstepRound::deadline_counts(std::size_t i) const {
  return started_ && !over_ && !health_.lost(i) && !done_[i];
}

LockstepRound::Decision LockstepRound::look(double now_s) {
  Decision d;
  if (wall_rules_off()) {
    d.lost = std::move(exited_);
    exited_.clear();
  } else {
    d.lost = check(now_s);
  }
  if (answers_ >= live()) {
    d.step = Step::kAdvance;
    return d;
  }
  if (now_s > sent_s_ + timeout_s_) {
    d.step = Step::kGiveUp;
    d.unresponsive = missing();
    return d;
  }
  if (now_s >= quiet_since_s_ + kResendPeriod_s) {
    d.step = Step::kResend;
    quiet_since_s_ = now_s;
  }
  d.wake_s = quiet_since_s_ + kResendPeriod_s;
  return d;
}

std::vector<std::size_t> LockstepRound::missing() const {
  std::vector<std::size_t> out;
  for (std::size_t i = 0; i < done_.size(); ++i)
    if (!health_.answered_tick(i, tick_) && !health_.lost(i)) out.push_back(i);
  return out;
}

bool LockstepRound::all_done(const std::vector<bool>& down) const {
  for (std::size_t i = 0; i < done_.size(); ++i)
    if (!done_[i] && !(health_.lost(i) && down[i])) return false;
  return true;
}

std::size_t LockstepRound::live() const {
  std::size_t n = 0;
  for (std::size_t i = 0; i < done_.size(); ++i) n += health_.lost(i) ? 0 : 1;
  return n;
}

}  // namespace continuum::sim
