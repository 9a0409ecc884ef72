// The participant lease of a secured participant (docs/security.md).
#pragma once

#include <algorithm>

namespace continuum::dds {

/// Seconds. Once a participant's lease expires on one side only (its peers
/// heard nothing from it for a lease while it still held them), Fast DDS
/// 2.9.1 never authenticates the pair again: the side that dropped it starts
/// a new handshake that the other, still holding the old session, ignores, so
/// the pair stays unmatched for good. A secured participant therefore
/// announces at least this lease; a dead process is still noticed at once by
/// its liveliness token (alive.hpp, 0.5 s), which does not depend on it.
inline constexpr double kSecuredMinLease_s = 20.0;

/// The lease, in s, a participant announces: the profile's `profile_lease_s`,
/// and for a secured one at least kSecuredMinLease_s.
constexpr double participant_lease_s(double profile_lease_s, bool secured) {
  return secured ? std::max(profile_lease_s, kSecuredMinLease_s) : profile_lease_s;
}

}  // namespace continuum::dds
