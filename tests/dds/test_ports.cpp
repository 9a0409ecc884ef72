// The RTPS port arithmetic that bounds a team on one host.
#include <gtest/gtest.h>

#include "continuum/dds/ports.hpp"

using continuum::dds::highest_port;
using continuum::dds::max_domain_for;

TEST(Ports, TheHighestPortIsTheUserUnicastOne) {
  EXPECT_EQ(highest_port(0, 0), 7411);  // Fast DDS's well-known first participant
  EXPECT_EQ(highest_port(150, 0), 44911);
  EXPECT_EQ(highest_port(150, 100), 45111);
}

TEST(Ports, LargeTeamsOnOneHostLoseTheHighestDomains) {
  // The paper's team (sim, five agents, monitor, launcher) fits every domain.
  EXPECT_EQ(max_domain_for(8), 232);
  EXPECT_EQ(max_domain_for(1), 232);
  EXPECT_EQ(max_domain_for(0), 232);
  // Domain 232 holds ids up to (65535 - 65411) / 2 = 62.
  EXPECT_EQ(max_domain_for(63), 232);
  EXPECT_EQ(max_domain_for(64), 231);
  EXPECT_LE(highest_port(232, 62), 65535);
  EXPECT_GT(highest_port(232, 63), 65535);
  // 100 agents with the simulator, monitor and launcher.
  EXPECT_EQ(max_domain_for(103), 231);
  EXPECT_LE(highest_port(max_domain_for(103), 102), 65535);
  EXPECT_EQ(max_domain_for(1000), 224);
  EXPECT_LE(highest_port(224, 999), 65535);
  EXPECT_GT(highest_port(225, 999), 65535);
  // More participants than ports on domain 0.
  EXPECT_EQ(max_domain_for(30000), -1);
}
