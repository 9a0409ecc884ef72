// When a secured process renews its participant (docs/security.md), with
// fabricated times: no processes, no sleeps.
#include "continuum/handshakes.hpp"

#include <gtest/gtest.h>

namespace {

using continuum::Handshakes;
using continuum::ParticipantRenewal;
using continuum::RenewalOptions;

TEST(Handshakes, APeerIsStalledOnlyOnceItsHandshakeIsPendingLongerThanTheLimit) {
  Handshakes h;
  h.discovered("g2", "continuum-agent-2", 10.0);
  EXPECT_TRUE(h.stalled(15.0, 5.0).empty());  // exactly the limit: not yet
  const auto s = h.stalled(15.25, 5.0);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].guid, "g2");
  EXPECT_EQ(s[0].name, "continuum-agent-2");
  EXPECT_DOUBLE_EQ(s[0].pending_s, 5.25);
}

TEST(Handshakes, AuthorizedRefusedAndRemovedPeersAreNotStalled) {
  Handshakes h;
  h.discovered("a", "auth", 0.0);
  h.discovered("r", "refused", 0.0);
  h.discovered("x", "gone", 0.0);
  h.discovered("p", "pending", 0.0);
  h.authorized("a");
  h.refused("r");
  h.removed("x");
  const auto s = h.stalled(100.0, 5.0);
  ASSERT_EQ(s.size(), 1u);
  EXPECT_EQ(s[0].name, "pending");
}

TEST(Handshakes, ARepeatedDiscoveryKeepsTheFirstTimeAndAnAuthorizationBeforeItCounts) {
  Handshakes h;
  h.discovered("g", "n", 1.0);
  h.discovered("g", "n", 9.0);  // Fast DDS reports some peers twice
  ASSERT_EQ(h.stalled(7.0, 5.0).size(), 1u);
  EXPECT_DOUBLE_EQ(h.stalled(7.0, 5.0)[0].pending_s, 6.0);
  // The authorization can be reported before the discovery.
  h.authorized("early");
  h.discovered("early", "e", 0.0);
  EXPECT_EQ(h.stalled(7.0, 5.0).size(), 1u);
}

TEST(Handshakes, StalledPeersComeOldestFirstAndAreDescribedByName) {
  Handshakes h;
  h.discovered("b", "continuum-monitor", 2.0);
  h.discovered("a", "", 1.0);  // an unnamed peer reads as its GUID prefix
  const auto s = h.stalled(8.0, 5.0);
  ASSERT_EQ(s.size(), 2u);
  EXPECT_EQ(continuum::describe(s), "a (pending 7.0 s), continuum-monitor (pending 6.0 s)");
}

TEST(ParticipantRenewal, RenewsWhileUnservedAndAHandshakeStalledUpToTheBound) {
  ParticipantRenewal r(RenewalOptions{5.0, 2});
  EXPECT_FALSE(r.due(false, 0));  // waiting, but every handshake is progressing
  EXPECT_TRUE(r.due(false, 1));
  EXPECT_TRUE(r.due(false, 3));
  EXPECT_FALSE(r.due(false, 1));  // the bound
  EXPECT_EQ(r.renewals(), 2);
  EXPECT_FALSE(r.served());
}

TEST(ParticipantRenewal, NeverRenewsOnceServed) {
  ParticipantRenewal r;
  EXPECT_FALSE(r.due(true, 1));  // a stalled peer it does not need
  EXPECT_TRUE(r.served());
  // A teammate left and another stalled: it keeps what it has.
  EXPECT_FALSE(r.due(false, 1));
  EXPECT_EQ(r.renewals(), 0);
}

TEST(ParticipantRenewal, OffWhenEitherOptionIsNotPositive) {
  for (const RenewalOptions off : {RenewalOptions{0.0, 3}, RenewalOptions{5.0, 0}}) {
    ParticipantRenewal r(off);
    EXPECT_FALSE(r.enabled());
    EXPECT_FALSE(r.due(false, 4));
    EXPECT_EQ(r.renewals(), 0);
  }
  EXPECT_TRUE(ParticipantRenewal().enabled());
}

TEST(ParticipantRenewal, TheLineNamesThePeersAndTheRenewal) {
  ParticipantRenewal r(RenewalOptions{5.0, 3});
  ASSERT_TRUE(r.due(false, 1));
  const std::vector<Handshakes::Stalled> stalled{{"01.0f.aa", "continuum-agent-2", 5.14},
                                                 {"01.0f.bb", "", 6.0}};
  EXPECT_EQ(continuum::renewal_line(stalled, "this monitor's", r),
            "the DDS Security handshake with continuum-agent-2 (pending 5.1 s), 01.0f.bb "
            "(pending 6.0 s) never completed: renewing this monitor's participant (renewal 1 of "
            "3; Fast DDS 2.9.1, docs/security.md)");
}

TEST(ParticipantRenewal, DefaultsAreTheDocumentedFigures) {
  const ParticipantRenewal r;
  EXPECT_DOUBLE_EQ(r.options().after_s, 5.0);
  EXPECT_EQ(r.options().max_renewals, 3);
}

}  // namespace
