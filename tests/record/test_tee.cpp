// record::Tee: one flight's channels on several sinks; a failing sink is left out.
#include <gtest/gtest.h>

#include <stdexcept>

#include "continuum/record/tee.hpp"

namespace continuum::record {
namespace {

struct Memory final : Sink {
  std::uint16_t first_id = 1;
  std::vector<std::string> topics;
  std::vector<std::pair<std::uint16_t, std::uint64_t>> written;
  int fail_after = -1;  ///< writes accepted before it throws; -1: never
  std::uint16_t add_channel(const Channel& c) override {
    topics.push_back(c.topic);
    return static_cast<std::uint16_t>(first_id + topics.size() - 1);
  }
  void write(std::uint16_t ch, std::uint64_t t, std::uint64_t,
             std::span<const std::uint8_t>) override {
    if (fail_after >= 0 && static_cast<int>(written.size()) >= fail_after)
      throw std::runtime_error("disk full");
    written.push_back({ch, t});
  }
};

TEST(Tee, RegistersEveryChannelOnEverySinkAndMapsTheirIds) {
  Memory a, b;
  b.first_id = 10;
  Tee tee;
  tee.add(a, "a");
  tee.add(b, "b");
  EXPECT_EQ(tee.add_channel({"/x", "json", {}}), 1);
  EXPECT_EQ(tee.add_channel({"/y", "json", {}}), 2);
  EXPECT_THROW(tee.add(a, "late"), std::logic_error);
  tee.write(2, 5, 5, {});
  tee.write(1, 6, 6, {});
  tee.write(0, 7, 7, {});  // no such channel
  tee.write(3, 7, 7, {});
  EXPECT_EQ(a.written, (std::vector<std::pair<std::uint16_t, std::uint64_t>>{{2, 5}, {1, 6}}));
  EXPECT_EQ(b.written, (std::vector<std::pair<std::uint16_t, std::uint64_t>>{{11, 5}, {10, 6}}));
}

TEST(Tee, WantsAChannelWhenAnySinkDoes) {
  struct Picky final : Sink {
    std::uint16_t add_channel(const Channel&) override { return ++n; }
    void write(std::uint16_t, std::uint64_t, std::uint64_t,
               std::span<const std::uint8_t>) override {}
    bool wants(std::uint16_t c) const override { return c == 2; }
    std::uint16_t n = 0;
  };
  Picky a, b;
  Tee one;
  one.add(a, "a");
  one.add_channel({"/x", "json", {}});
  one.add_channel({"/y", "json", {}});
  EXPECT_FALSE(one.wants(1));
  EXPECT_TRUE(one.wants(2));
  EXPECT_FALSE(one.wants(3));
  Memory m;
  Tee both;
  both.add(b, "picky");
  both.add(m, "all");
  both.add_channel({"/x", "json", {}});
  EXPECT_TRUE(both.wants(1));  // Memory wants everything (Sink's default)
}

TEST(Tee, ASinkThatThrowsIsLeftOutAndTheOthersGoOn) {
  Memory a, b;
  a.fail_after = 1;
  std::vector<std::string> failures;
  Tee tee([&](const std::string& name, const std::string& what) {
    failures.push_back(name + ": " + what);
  });
  tee.add(a, "recording");
  tee.add(b, "live");
  const auto ch = tee.add_channel({"/x", "json", {}});
  for (std::uint64_t t = 0; t < 4; ++t) tee.write(ch, t, t, {});
  EXPECT_EQ(a.written.size(), 1u);
  EXPECT_EQ(b.written.size(), 4u);
  EXPECT_EQ(failures, (std::vector<std::string>{"recording: disk full"}));
  EXPECT_EQ(tee.error(0), "disk full");
  EXPECT_EQ(tee.error(1), "");
}

}  // namespace
}  // namespace continuum::record
