// The participant lease of a secured participant (docs/security.md) and of a
// discovery server's client (docs/deploy.md, "Discovery").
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

/// Seconds. Fast DDS 2.9.1's discovery server that lets a client's lease
/// expire (a client or the server starved of CPU for a lease, as a hundred
/// processes starting on two cores are) forgets the client's endpoints, and
/// when the client announces itself again it skips the endpoints the client
/// does not send again ("Writer ... has no associated participant"), so
/// those stay unmatched for good. A client of a server therefore announces
/// at least this lease; a dead process is still noticed at once by its
/// liveliness token.
inline constexpr double kServerClientMinLease_s = 20.0;

/// The lease, in s, a participant announces: the profile's `profile_lease_s`,
/// for a secured one at least kSecuredMinLease_s, for a client of a discovery
/// server at least kServerClientMinLease_s.
constexpr double participant_lease_s(double profile_lease_s, bool secured,
                                     bool server_client = false) {
  double s = profile_lease_s;
  if (secured) s = std::max(s, kSecuredMinLease_s);
  if (server_client) s = std::max(s, kServerClientMinLease_s);
  return s;
}

}  // namespace continuum::dds
