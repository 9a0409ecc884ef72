// How the team's participants discover each other: the launcher's choice
// between multicast (SIMPLE) discovery and a Fast DDS discovery server, from
// the team's size and the command line (docs/deploy.md, "Discovery"). Pure: no
// processes, no DDS; the caller says whether fast-discovery-server is installed.
#pragma once

#include <nlohmann/json.hpp>

#include <cstddef>
#include <optional>
#include <string>

namespace continuum::launch {

/// What --discovery asks for.
enum class DiscoveryRequest {
  kAuto,       ///< the launcher chooses (the default)
  kMulticast,  ///< SIMPLE discovery by multicast on the profile's interfaces
  kServer,     ///< a discovery server started by the launcher (also --discovery-server)
};

/// "auto", "multicast", "server"; nullopt for anything else.
std::optional<DiscoveryRequest> parse_discovery_request(const std::string& s);
const char* to_string(DiscoveryRequest r);

/// Above this many agents the launcher's automatic choice is the discovery
/// server: with multicast every participant receives every other's
/// announcements and endpoints, so discovery work grows with the square of the
/// team, and with the server each receives only what it matches, through one
/// peer (docs/deploy.md, "Discovery").
inline constexpr std::size_t kServerDiscoveryAbove = 20;

struct DiscoveryInputs {
  std::size_t agents = 0;
  DiscoveryRequest request = DiscoveryRequest::kAuto;
  bool secure = false;            ///< DDS Security (--secure or security.enabled)
  bool server_installed = false;  ///< fast-discovery-server found on PATH
  bool mission_only = false;      ///< --mission-only: the compose file sets the discovery
};

struct DiscoveryChoice {
  bool server = false;  ///< true: the discovery server, false: multicast
  std::string why;      ///< the reason, one clause ("100 agents, more than 20")
  /// "discovery server (100 agents, more than 20)" / "multicast (5 agents, at most 20)".
  std::string line() const;
  /// {"mode": "server"|"multicast", "requested": "auto"|..., "why": "..."}
  nlohmann::json json(DiscoveryRequest requested) const;
  bool operator==(const DiscoveryChoice&) const = default;
};

/// The discovery for a team: what was asked for, when it was asked for
/// (a secured team asking for the server is refused earlier, by
/// secure_options()); on kAuto the server for more than kServerDiscoveryAbove
/// agents, unless the team is secured (Fast DDS 2.9 has no secure discovery
/// server), the server is not installed, or the run is --mission-only.
DiscoveryChoice choose_discovery(const DiscoveryInputs& in);

}  // namespace continuum::launch
