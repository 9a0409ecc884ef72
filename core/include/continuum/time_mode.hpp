// Lockstep or real time: the one choice every process of a team makes alike.
#pragma once

namespace continuum {

enum class TimeMode {
  /// The simulator advances a tick only when every vehicle answered: wall time
  /// is not simulated time, so nothing that changes a flight may depend on it.
  kLockstep,
  /// Ticks are paced by the wall clock (--realtime): a late sample is a lost one.
  kRealtime,
};

}  // namespace continuum
