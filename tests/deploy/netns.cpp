#include "netns.hpp"

#include <unistd.h>

#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

#include "../e2e/run.hpp"

namespace continuum::test {

namespace {

const std::string kIp = "/usr/sbin/ip";

std::string script() { return bin("continuum-netns"); }

long long eth0_bytes(const std::string& ns, const char* dir) {
  const auto r = run({kIp, "-n", ns, "-s", "-j", "link", "show", "eth0"}, 10);
  if (r.status != 0) throw std::runtime_error("ip -n " + ns + " link: " + r.err);
  return nlohmann::json::parse(r.out).at(0).at("stats64").at(dir).at("bytes").get<long long>();
}

}  // namespace

std::string TestNetwork::unavailable_reason() {
  if (::access(kIp.c_str(), X_OK) != 0) return kIp + " not found (Debian package iproute2)";
  if (::geteuid() != 0) return "not root: ip netns needs CAP_SYS_ADMIN";
  // Root may still lack the capability (e.g. an unprivileged container): try.
  const std::string probe = "continuum-test-" + std::to_string(::getpid()) + "-probe";
  const auto r = run({kIp, "netns", "add", probe}, 10);
  if (r.status != 0) return "ip netns add failed: " + r.err;
  run({kIp, "netns", "delete", probe}, 10);
  return {};
}

TestNetwork::TestNetwork(const std::vector<std::string>& roles, bool multicast)
    : prefix_("continuum-test-" + std::to_string(::getpid())) {
  run({script(), "prune"}, 60);
  run({script(), "down", prefix_}, 60);  // a previous test of this process, if any
  std::vector<std::string> argv{script(), "up"};
  if (!multicast) argv.push_back("--no-multicast");
  argv.push_back(prefix_);
  argv.insert(argv.end(), roles.begin(), roles.end());
  const auto r = run(argv, 120);
  if (r.status != 0) throw std::runtime_error("continuum-netns up failed: " + r.err);
  std::istringstream in(r.out);
  for (std::string role, addr; in >> role >> addr;) addresses_[role] = addr;
  if (addresses_.size() != roles.size())
    throw std::runtime_error("continuum-netns up printed: " + r.out);
}

TestNetwork::~TestNetwork() { run({script(), "down", prefix_}, 60); }

long long TestNetwork::rx_bytes(const std::string& role) const {
  return eth0_bytes(prefix_ + "-" + role, "rx");
}
long long TestNetwork::tx_bytes(const std::string& role) const {
  return eth0_bytes(prefix_ + "-" + role, "tx");
}

}  // namespace continuum::test
