#include "continuum/stamp_clock.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>

namespace continuum {

namespace {
// Bounds the memory a sender flooding future stamps can take.
constexpr std::size_t kMaxRemembered = 64;
}  // namespace

StampClock::StampClock(std::size_t team_size)
    : senders_needed_(std::min<std::size_t>(team_size, 2)) {
  if (team_size == 0) throw std::invalid_argument("StampClock: a team has at least one sender");
}

void StampClock::advance(double t_s) {
  now_s_ = std::max(now_s_.value_or(t_s), t_s);
  // What is no longer beyond the clock cannot confirm a jump.
  std::erase_if(rejected_, [&](const Rejected& r) { return r.stamp_s <= *now_s_; });
}

bool StampClock::future_stamp(int id, double stamp_s, double max_future_s) {
  if (!now_s_) return false;
  // Only stamps that agree with this one (within max_future) confirm it.
  std::erase_if(rejected_, [&](const Rejected& r) {
    return r.stamp_s <= *now_s_ || std::abs(r.stamp_s - stamp_s) > max_future_s;
  });
  rejected_.push_back({id, stamp_s});
  while (rejected_.size() > kMaxRemembered) rejected_.pop_front();
  std::set<int> senders;
  for (const Rejected& r : rejected_) senders.insert(r.id);
  if (rejected_.size() < kConfirmations || senders.size() < senders_needed_) return false;
  double oldest = stamp_s;
  for (const Rejected& r : rejected_) oldest = std::min(oldest, r.stamp_s);
  ++jumps_;
  largest_jump_s_ = std::max(largest_jump_s_, oldest - *now_s_);
  now_s_ = oldest;
  rejected_.clear();
  return true;
}

void StampClock::reset() {
  now_s_.reset();
  rejected_.clear();
}

}  // namespace continuum
