// The participant lease a secured participant announces (lease.hpp).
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
