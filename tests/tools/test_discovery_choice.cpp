// The launcher's choice of discovery (tools/launch/discovery.hpp): what the
// command line asks for, the team's size, security, an installed server.
#include "discovery.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace cl = continuum::launch;
using cl::DiscoveryRequest;
using ::testing::HasSubstr;

namespace {

cl::DiscoveryInputs team(std::size_t agents, DiscoveryRequest r = DiscoveryRequest::kAuto) {
  cl::DiscoveryInputs in;
  in.agents = agents;
  in.request = r;
  in.server_installed = true;
  return in;
}

}  // namespace

TEST(DiscoveryChoice, AutoTakesMulticastUpToTheBoundAndTheServerAbove) {
  EXPECT_FALSE(cl::choose_discovery(team(1)).server);
  EXPECT_FALSE(cl::choose_discovery(team(5)).server);
  EXPECT_FALSE(cl::choose_discovery(team(cl::kServerDiscoveryAbove)).server);
  EXPECT_TRUE(cl::choose_discovery(team(cl::kServerDiscoveryAbove + 1)).server);
  EXPECT_TRUE(cl::choose_discovery(team(100)).server);
  EXPECT_TRUE(cl::choose_discovery(team(200)).server);
  EXPECT_EQ(cl::choose_discovery(team(100)).line(), "discovery server (100 agents, more than 20)");
  EXPECT_EQ(cl::choose_discovery(team(5)).line(), "multicast (5 agents, at most 20)");
  EXPECT_EQ(cl::choose_discovery(team(1)).line(), "multicast (1 agent, at most 20)");
}

TEST(DiscoveryChoice, WhatIsAskedForIsTaken) {
  EXPECT_TRUE(cl::choose_discovery(team(5, DiscoveryRequest::kServer)).server);
  EXPECT_FALSE(cl::choose_discovery(team(100, DiscoveryRequest::kMulticast)).server);
  EXPECT_EQ(cl::choose_discovery(team(100, DiscoveryRequest::kMulticast)).line(),
            "multicast (asked for)");
  // Asked for, the server is looked for later (deployment() refuses without it).
  auto in = team(5, DiscoveryRequest::kServer);
  in.server_installed = false;
  EXPECT_TRUE(cl::choose_discovery(in).server);
}

TEST(DiscoveryChoice, AutoKeepsMulticastWhenTheServerCannotServe) {
  auto secured = team(100);
  secured.secure = true;
  EXPECT_FALSE(cl::choose_discovery(secured).server);
  EXPECT_THAT(cl::choose_discovery(secured).why, HasSubstr("secured"));
  auto missing = team(100);
  missing.server_installed = false;
  EXPECT_FALSE(cl::choose_discovery(missing).server);
  EXPECT_THAT(cl::choose_discovery(missing).why, HasSubstr("fast-discovery-server"));
  auto mission = team(100);
  mission.mission_only = true;
  EXPECT_FALSE(cl::choose_discovery(mission).server);
}

TEST(DiscoveryChoice, RequestsParseAndTheJsonSaysWhatWasChosen) {
  EXPECT_EQ(cl::parse_discovery_request("auto"), DiscoveryRequest::kAuto);
  EXPECT_EQ(cl::parse_discovery_request("multicast"), DiscoveryRequest::kMulticast);
  EXPECT_EQ(cl::parse_discovery_request("server"), DiscoveryRequest::kServer);
  EXPECT_EQ(cl::parse_discovery_request("Server"), std::nullopt);
  EXPECT_EQ(cl::parse_discovery_request(""), std::nullopt);
  const auto j = cl::choose_discovery(team(100)).json(DiscoveryRequest::kAuto);
  EXPECT_EQ(j["mode"], "server");
  EXPECT_EQ(j["requested"], "auto");
  EXPECT_EQ(j["why"], "100 agents, more than 20");
  EXPECT_EQ(cl::choose_discovery(team(5)).json(DiscoveryRequest::kAuto)["mode"], "multicast");
}
