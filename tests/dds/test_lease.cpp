// The participant lease a secured participant and a discovery server's client
// announce (lease.hpp).
#include <gtest/gtest.h>

#include "continuum/dds/lease.hpp"

namespace cdds = continuum::dds;

TEST(ParticipantLease, UnsecuredKeepsTheProfilesLease) {
  EXPECT_EQ(cdds::participant_lease_s(3.0, false), 3.0);
  EXPECT_EQ(cdds::participant_lease_s(60.0, false), 60.0);
}

TEST(ParticipantLease, SecuredAnnouncesAtLeastTheSecuredMinimum) {
  // The localhost and multihost profiles' 3 s: a one-sided expiry there
  // leaves a secured pair unmatched for good.
  EXPECT_EQ(cdds::participant_lease_s(3.0, true), cdds::kSecuredMinLease_s);
  EXPECT_EQ(cdds::kSecuredMinLease_s, 20.0);
  EXPECT_EQ(cdds::participant_lease_s(20.0, true), 20.0);
  EXPECT_EQ(cdds::participant_lease_s(45.0, true), 45.0);
}

TEST(ParticipantLease, AClientOfADiscoveryServerAnnouncesAtLeastTheClientMinimum) {
  EXPECT_EQ(cdds::kServerClientMinLease_s, 20.0);
  EXPECT_EQ(cdds::participant_lease_s(3.0, false, true), cdds::kServerClientMinLease_s);
  EXPECT_EQ(cdds::participant_lease_s(3.0, true, true), 20.0);
  EXPECT_EQ(cdds::participant_lease_s(30.0, false, true), 30.0);
  EXPECT_EQ(cdds::participant_lease_s(3.0, false, false), 3.0);
}
