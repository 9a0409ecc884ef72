// A receiver's clock made of the stamps it receives: what the monitor judges
// states against when it has no ground truth (a real flight), and has no
// simulated time of its own. DDS-free and handed every stamp, so that it is
// unit-tested with fabricated ones.
//
// Trusted times (ground truth, accepted states) advance it. A state stamped
// beyond max_future of it is rejected, so that one sender's wild stamp cannot
// move the clock and make every other state look too old. But when the
// receiver heard nothing for longer than max_future (its process stalled, its
// link dropped out, in lockstep the team ran ahead) every later state is
// "future" too; the clock then jumps to them once they agree: kConfirmations
// rejected stamps from at least two senders (the one sender of a one-vehicle
// team), all within max_future of each other.
#pragma once

#include <cstddef>
#include <deque>
#include <optional>

namespace continuum {

class StampClock {
 public:
  /// team_size: how many senders there are (>= 1).
  explicit StampClock(std::size_t team_size);

  /// The newest trusted time (s); none before the first.
  std::optional<double> now_s() const { return now_s_; }
  /// A trusted time: the clock moves to it if it is later.
  void advance(double t_s);
  /// Sender `id`'s stamp was rejected as later than now + max_future_s. Returns
  /// whether that made the clock jump (to the oldest agreeing stamp, so that
  /// every agreeing one is now within the limits): the caller checks the
  /// state again.
  bool future_stamp(int id, double stamp_s, double max_future_s);
  /// The stream starts again (a renewed participant): no clock until the next
  /// trusted time.
  void reset();
  /// Jumps so far, and the largest one (s).
  std::size_t jumps() const { return jumps_; }
  double largest_jump_s() const { return largest_jump_s_; }

  static constexpr std::size_t kConfirmations = 3;

 private:
  struct Rejected {
    int id;
    double stamp_s;
  };
  std::size_t senders_needed_;
  std::optional<double> now_s_;
  std::deque<Rejected> rejected_;  ///< agreeing "future" stamps, oldest first
  std::size_t jumps_ = 0;
  double largest_jump_s_ = 0.0;
};

}  // namespace continuum
