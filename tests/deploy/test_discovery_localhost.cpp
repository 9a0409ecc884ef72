// continuum-launch --discovery-server on one machine (no namespaces, so it runs
// without root too): the single vehicle's flight with every process a client
// of the server the launcher starts.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "../e2e/run.hpp"

using continuum::test::bin;
using continuum::test::run;
using continuum::test::source;
using nlohmann::json;

TEST(DiscoveryServerLocalhost, SingleVehicleFlightThroughTheServer) {
  const auto r = run({bin("continuum-launch"), source("config/single_square.yaml"), "--json",
                      "--discovery-server", "--timeout", "200"},
                     300);
  const std::string tail = r.err.substr(r.err.size() > 4000 ? r.err.size() - 4000 : 0);
  EXPECT_EQ(r.status, 0) << tail;
  EXPECT_NE(r.err.find("continuum-launch: discovery server on 127.0.0.1:"), std::string::npos)
      << tail;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["outcome"], "flight_ended");
  EXPECT_TRUE(j["monitor"]["held"].get<bool>());
  ASSERT_TRUE(j["processes"].contains("discovery")) << j["processes"].dump();
  for (const auto& [name, how] : j["processes"].items())
    EXPECT_EQ(how, "exited with status 0") << name;
}
