// A private network of namespaces for one test (tools/netns/continuum-netns):
// created in the constructor, removed in the destructor - on failure too - and
// named continuum-test-<pid>-*, so a run that was killed before it could clean
// up is pruned by the next one and parallel runs never share a name.
#pragma once

#include <map>
#include <string>
#include <vector>

namespace continuum::test {

class TestNetwork {
 public:
  /// Why namespaces cannot be made here (e.g. not root), or empty if they can.
  static std::string unavailable_reason();

  /// multicast false: the bridge forwards no multicast (continuum-netns --no-multicast).
  TestNetwork(const std::vector<std::string>& roles, bool multicast);
  ~TestNetwork();
  TestNetwork(const TestNetwork&) = delete;
  TestNetwork& operator=(const TestNetwork&) = delete;

  const std::string& prefix() const { return prefix_; }
  const std::string& address(const std::string& role) const { return addresses_.at(role); }
  /// Bytes received / sent on eth0 of PREFIX-role so far (ip -s -j link).
  long long rx_bytes(const std::string& role) const;
  long long tx_bytes(const std::string& role) const;

 private:
  std::string prefix_;
  std::map<std::string, std::string> addresses_;
};

}  // namespace continuum::test
