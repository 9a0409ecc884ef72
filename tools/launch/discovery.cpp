#include "discovery.hpp"

namespace continuum::launch {

std::optional<DiscoveryRequest> parse_discovery_request(const std::string& s) {
  if (s == "auto") return DiscoveryRequest::kAuto;
  if (s == "multicast") return DiscoveryRequest::kMulticast;
  if (s == "server") return DiscoveryRequest::kServer;
  return std::nullopt;
}

const char* to_string(DiscoveryRequest r) {
  switch (r) {
    case DiscoveryRequest::kAuto:
      return "auto";
    case DiscoveryRequest::kMulticast:
      return "multicast";
    case DiscoveryRequest::kServer:
      return "server";
  }
  return "auto";
}

std::string DiscoveryChoice::line() const {
  return std::string(server ? "discovery server" : "multicast") + " (" + why + ")";
}

nlohmann::json DiscoveryChoice::json(DiscoveryRequest requested) const {
  return {
      {"mode", server ? "server" : "multicast"}, {"requested", to_string(requested)}, {"why", why}};
}

DiscoveryChoice choose_discovery(const DiscoveryInputs& in) {
  const std::string team = std::to_string(in.agents) + (in.agents == 1 ? " agent" : " agents");
  const std::string bound = std::to_string(kServerDiscoveryAbove);
  switch (in.request) {
    case DiscoveryRequest::kMulticast:
      return {false, "asked for"};
    case DiscoveryRequest::kServer:
      return {true, "asked for"};
    case DiscoveryRequest::kAuto:
      break;
  }
  if (in.mission_only) return {false, "--mission-only: the team's environment names any server"};
  if (in.agents <= kServerDiscoveryAbove) return {false, team + ", at most " + bound};
  if (in.secure)
    return {false, team + ", but secured: Fast DDS 2.9 has no secure discovery server"};
  if (!in.server_installed)
    return {false, team + ", but fast-discovery-server (fastdds-tools) is not on PATH"};
  return {true, team + ", more than " + bound};
}

}  // namespace continuum::launch
