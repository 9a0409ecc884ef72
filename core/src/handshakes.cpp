#include "continuum/handshakes.hpp"

#include <algorithm>
#include <cstdio>

namespace continuum {

void Handshakes::discovered(const std::string& guid, const std::string& name, double t_s) {
  peers_.try_emplace(guid, Peer{name, t_s, Stage::kPending});
}

void Handshakes::authorized(const std::string& guid) { peers_[guid].stage = Stage::kAuthorized; }

void Handshakes::refused(const std::string& guid) { peers_[guid].stage = Stage::kRefused; }

void Handshakes::removed(const std::string& guid) { peers_.erase(guid); }

std::vector<Handshakes::Stalled> Handshakes::stalled(double t_s, double after_s) const {
  std::vector<Stalled> out;
  for (const auto& [guid, p] : peers_)
    if (p.stage == Stage::kPending && t_s - p.discovered_s > after_s)
      out.push_back({guid, p.name, t_s - p.discovered_s});
  std::stable_sort(out.begin(), out.end(),
                   [](const Stalled& a, const Stalled& b) { return a.pending_s > b.pending_s; });
  return out;
}

bool ParticipantRenewal::due(bool needs_met, std::size_t stalled) {
  if (needs_met) served_ = true;
  if (!enabled() || served_ || stalled == 0 || renewals_ >= opt_.max_renewals) return false;
  ++renewals_;
  return true;
}

std::string describe(const std::vector<Handshakes::Stalled>& stalled) {
  std::string out;
  for (const auto& s : stalled) {
    char pending[48];
    std::snprintf(pending, sizeof pending, " (pending %.1f s)", s.pending_s);
    out += (out.empty() ? "" : ", ") + (s.name.empty() ? s.guid : s.name) + pending;
  }
  return out;
}

std::string renewal_line(const std::vector<Handshakes::Stalled>& stalled, const std::string& whose,
                         const ParticipantRenewal& renewal) {
  return "the DDS Security handshake with " + describe(stalled) + " never completed: renewing " +
         whose + " participant (renewal " + std::to_string(renewal.renewals()) + " of " +
         std::to_string(renewal.options().max_renewals) + "; Fast DDS 2.9.1, docs/security.md)";
}

}  // namespace continuum
