#include "preflight.hpp"

#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>

#include "continuum/dds/grants.hpp"
#include "continuum/dds/ports.hpp"
#include "continuum/dds/security.hpp"
#include "continuum/record/ws_protocol.hpp"
#include "pki.hpp"

namespace continuum::launch {

namespace fs = std::filesystem;

namespace {}  // namespace

Check check_foxglove(const Options& opt) {
  if (opt.foxglove.empty() || !opt.emit_compose.empty() || opt.mission_only) return std::nullopt;
  record::ListenAddress at;
  try {
    at = record::parse_listen_address(opt.foxglove);
  } catch (const std::invalid_argument& e) {
    return Refusal{std::string("--foxglove ") + e.what()};
  }
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  const std::string port = std::to_string(at.port);
  if (const int rc = ::getaddrinfo(at.host.c_str(), port.c_str(), &hints, &found); rc != 0)
    return Refusal{"--foxglove " + opt.foxglove + ": " + ::gai_strerror(rc)};
  std::string err;
  const int fd = ::socket(found->ai_family, found->ai_socktype, found->ai_protocol);
  if (fd < 0) {
    err = std::strerror(errno);
  } else {
    const int one = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);  // as the monitor binds
    if (::bind(fd, found->ai_addr, found->ai_addrlen) != 0) err = std::strerror(errno);
    ::close(fd);
  }
  ::freeaddrinfo(found);
  if (!err.empty()) return Refusal{"--foxglove " + opt.foxglove + ": cannot listen there: " + err};
  return std::nullopt;
}

Check secure_options(Options& opt, const TeamConfig& cfg, std::optional<TempDir>& run_pki) {
  const bool secure = opt.secure || cfg.security.enabled;
  if (!opt.pki.empty() && !secure)
    return Refusal{"--pki " + opt.pki + " without --secure (or security.enabled in the config)"};
  if (secure && opt.discovery_server)
    return Refusal{
        "security.enabled and --discovery-server do not go together with Fast DDS 2.9 (no "
        "secure discovery server before 2.10; docs/security.md)"};
  if (secure && cfg.vehicle.interface == VehicleInterface::kPx4)
    return Refusal{
        "vehicle.interface px4 is not secured: PX4's uXRCE-DDS topics are outside the team's "
        "permissions (docs/px4.md)"};
  opt.secure = secure;
  if (!secure) return std::nullopt;
  if (opt.pki.empty()) opt.pki = cfg.security.pki;
  if (opt.pki.empty()) {
    try {
      if (!opt.emit_compose.empty()) {
        opt.pki = fs::absolute(opt.emit_compose).string() + ".pki";
        std::error_code ec;
        if (!fs::exists(opt.pki, ec)) pki::create_pki(cfg, {opt.pki, false, {}});
      } else {
        run_pki.emplace("continuum-pki");
        opt.pki = run_pki->path() + "/pki";
        pki::create_pki(cfg, {opt.pki, false, {}});
      }
    } catch (const std::exception& e) {
      return Refusal{std::string("PKI: ") + e.what(), kExitFailure};
    }
  }
  opt.pki = fs::absolute(opt.pki).string();
  return std::nullopt;
}

Check emit_compose(const Options& opt, const TeamConfig& cfg) {
  std::ofstream out(opt.emit_compose);
  out << compose_yaml(opt, cfg);
  out.close();
  if (!out) return Refusal{"cannot write " + opt.emit_compose};
  return std::nullopt;
}

Check check_programs(const std::string& bin_dir) {
  for (const char* name : {"continuum-sim", "continuum-agent", "continuum-monitor"}) {
    const fs::path p = fs::path(bin_dir) / name;
    if (::access(p.c_str(), X_OK) != 0)
      return Refusal{p.string() + ": " + std::strerror(errno) + " (use --bin-dir)"};
  }
  return std::nullopt;
}

Check use_dds_profile(const Options& opt, std::string& profile) {
  std::error_code ec;
  const std::string arg = opt.dds_profile.empty() ? default_dds_profile() : opt.dds_profile;
  const fs::path p = fs::absolute(arg, ec);
  if (ec || !fs::is_regular_file(p, ec) || ::access(p.c_str(), R_OK) != 0)
    return Refusal{"DDS profile " + arg + " is not a readable file" +
                   (opt.dds_profile.empty() ? " (set CONTINUUM_CONFIG_DIR or --dds-profile)" : "")};
  profile = p.string();
  ::setenv("FASTRTPS_DEFAULT_PROFILES_FILE", profile.c_str(), 1);
  return std::nullopt;
}

Check check_identities(const Options& opt, const TeamConfig& cfg, int domain) {
  if (!opt.secure) return std::nullopt;
  std::vector<std::string> ids{dds::kOperatorIdentity};
  if (!opt.mission_only) {
    ids.insert(ids.end(), {dds::kSimIdentity, dds::kMonitorIdentity});
    for (const auto& a : cfg.agents) ids.push_back(dds::agent_identity(a.id));
  }
  for (const auto& id : ids)
    if (std::string err = dds::check_identity_dir((fs::path(opt.pki) / id).string(), domain, id);
        !err.empty())
      return Refusal{"DDS Security: " + err};
  return std::nullopt;
}

std::string discovery_advice(const Options& opt, const TeamConfig& cfg) {
  if (opt.discovery != DiscoveryRequest::kMulticast || opt.secure ||
      cfg.agents.size() <= kServerDiscoveryAbove)
    return {};
  return std::to_string(cfg.agents.size()) +
         " agents: the discovery server (--discovery auto or server) discovers and flies a team "
         "this large faster than multicast discovery (docs/deploy.md, \"Discovery\")";
}

Check deployment(const Options& opt, const TeamConfig& cfg, Deployment& dep) {
  std::error_code ec;
  if (!opt.netns.empty()) {
    dep.ip_exe = find_executable("ip", "/usr/sbin");
    if (dep.ip_exe.empty()) dep.ip_exe = find_executable("ip", "/sbin");
    if (dep.ip_exe.empty()) return Refusal{"--netns needs ip(8) (Debian package iproute2)"};
    for (const auto& role : netns_roles(opt, cfg)) {
      const std::string name = netns_name(opt.netns, role);
      if (!fs::exists(netns_path(name), ec))
        return Refusal{"--netns " + opt.netns + ": network namespace " + name +
                       " does not exist (" + netns_path(name) +
                       "); create it with ip netns add (docs/deploy.md)"};
    }
  }
  if (const std::string advice = discovery_advice(opt, cfg); !advice.empty())
    std::cerr << "continuum-launch: " << advice << "\n";
  if (opt.discovery_server) {
    dep.discovery_exe = find_discovery_server();
    if (dep.discovery_exe.empty())
      return Refusal{
          "--discovery-server needs fast-discovery-server (Debian package fastdds-tools) on "
          "PATH"};
    if (const std::string p = default_config_dir() + "/dds_discovery_server.xml";
        fs::is_regular_file(p, ec))
      dep.discovery_profile = p;
    const std::string ns = opt.netns.empty() ? "" : netns_path(netns_name(opt.netns, "discovery"));
    std::string err;
    if (!probe_discovery_endpoint(ns, dep.discovery_address, dep.discovery_port, &err))
      return Refusal{"discovery server: " + err};
    ::setenv("ROS_DISCOVERY_SERVER", discovery_env(dep).c_str(), 1);
  }
  if (!opt.netns.empty())
    if (const std::string err = enter_netns(netns_path(netns_name(opt.netns, "launch")));
        !err.empty())
      return Refusal{"--netns: " + err};
  return std::nullopt;
}

Check lock_domain(const Options& opt, const TeamConfig& cfg, std::optional<DomainLock>& lock) {
  const std::string lock_dir = domain_lock_dir();
  // The simulator, the agents, the monitor and this launcher share the host
  // (in --netns every namespace is a host of its own, but the bound is cheap).
  const int participants = static_cast<int>(cfg.agents.size()) + 3;
  const int last_domain = std::min(DomainLock::kLastAuto, dds::max_domain_for(participants));
  if (last_domain < DomainLock::kFirstAuto)
    return Refusal{std::to_string(participants) +
                   " DDS participants on one host exceed the RTPS port range on every domain"};
  if (opt.domain && *opt.domain > last_domain)
    return Refusal{"on domain " + std::to_string(*opt.domain) + " the team's " +
                   std::to_string(participants) +
                   " DDS participants (simulator, agents, monitor, launcher) would need ports up "
                   "to " +
                   std::to_string(dds::highest_port(*opt.domain, participants - 1)) +
                   ", beyond 65535: choose a domain of at most " + std::to_string(last_domain)};
  try {
    if (opt.domain) {
      lock = DomainLock::try_acquire(*opt.domain, lock_dir);
      if (!lock)
        return Refusal{"domain " + std::to_string(*opt.domain) +
                       " is in use by another continuum-launch (" + lock_dir + "/" +
                       std::to_string(*opt.domain) +
                       ".lock is locked); choose another or omit --domain"};
    } else {
      lock = DomainLock::acquire_any(static_cast<std::uint64_t>(::getpid()), lock_dir,
                                     DomainLock::kFirstAuto, last_domain);
      if (!lock)
        return Refusal{"every DDS domain in [" + std::to_string(DomainLock::kFirstAuto) + ", " +
                           std::to_string(last_domain) + "] is locked by another launcher",
                       kExitFailure};
    }
  } catch (const std::runtime_error& e) {
    return Refusal{e.what(), kExitFailure};
  }
  return std::nullopt;
}

}  // namespace continuum::launch
