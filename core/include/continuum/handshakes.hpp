// Secured discovery that stalls: Fast DDS 2.9.1 can leave a pair of secured
// participants that discovered each other unauthenticated for good (both sides
// report the other discovered and neither ever authorizes it; ~3% of pairs
// here, docs/security.md), while a normal handshake completes in about a
// second. A new participant is authenticated afresh by everyone, so a process
// whose readers stay unmatched because of such a peer renews its participant.
// Pure: the DDS listener feeds the events and a steady wall time (s).
#pragma once

#include <cstddef>
#include <map>
#include <string>
#include <vector>

namespace continuum {

/// The peers one participant discovered and what became of their handshakes.
class Handshakes {
 public:
  /// Peer `guid` (named `name`) discovered at t_s; a second report keeps the first time.
  void discovered(const std::string& guid, const std::string& name, double t_s);
  /// Authenticated: no longer pending. Also for a peer never reported discovered.
  void authorized(const std::string& guid);
  /// Refused (a foreign CA, a bad certificate): Fast DDS gave its answer, so
  /// the handshake is not stalled.
  void refused(const std::string& guid);
  /// Gone (removed or its lease dropped): forgotten.
  void removed(const std::string& guid);

  struct Stalled {
    std::string guid, name;
    double pending_s;  ///< since its discovery
  };
  /// Peers discovered more than `after_s` before t_s and neither authorized nor refused, oldest
  /// first.
  std::vector<Stalled> stalled(double t_s, double after_s) const;

 private:
  enum class Stage { kPending, kAuthorized, kRefused };
  struct Peer {
    std::string name;
    double discovered_s = 0.0;
    Stage stage = Stage::kPending;
  };
  std::map<std::string, Peer> peers_;
};

struct RenewalOptions {
  /// A handshake pending this long (s, wall) is taken for stalled: ~1 s is
  /// the normal handshake here, and a lost message is resent after 0.5, 1, 2 s.
  double after_s = 5.0;
  int max_renewals = 3;  ///< per process
};

/// When a secured process renews its participant: while what it waits for
/// (its readers of the team) is not all matched, some handshake has stalled,
/// and renewals are left. Once everything it waits for has matched it never
/// renews again: a process that has been served must not drop its team for a
/// teammate that left. Times are the caller's steady wall clock (s).
class ParticipantRenewal {
 public:
  explicit ParticipantRenewal(RenewalOptions opt = {}) : opt_(opt) {}

  /// True: renew now (counted). `needs_met`: every reader it waits for has matched;
  /// `stalled`: Handshakes::stalled(t, options().after_s).size() of the current participant.
  /// Never true while renewal is off (after_s or max_renewals not positive).
  bool due(bool needs_met, std::size_t stalled);
  bool enabled() const { return opt_.after_s > 0.0 && opt_.max_renewals > 0; }
  int renewals() const { return renewals_; }
  bool served() const { return served_; }  ///< its needs were met once
  const RenewalOptions& options() const { return opt_; }

 private:
  RenewalOptions opt_;
  int renewals_ = 0;
  bool served_ = false;
};

/// "continuum-agent-2 (pending 5.1 s)" for every stalled peer, comma-separated.
std::string describe(const std::vector<Handshakes::Stalled>& stalled);

/// What a process says as it renews: "the DDS Security handshake with
/// <describe(stalled)> never completed: renewing <whose> participant (renewal
/// k of n; Fast DDS 2.9.1, docs/security.md)", k being the renewal just due.
std::string renewal_line(const std::vector<Handshakes::Stalled>& stalled, const std::string& whose,
                         const ParticipantRenewal& renewal);

}  // namespace continuum
