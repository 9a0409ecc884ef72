// node::returns_within: the bound on a DDS teardown that may never return.
#include <gtest/gtest.h>

#include <atomic>
#include <future>

#include "continuum/node/bounded.hpp"

namespace {

using continuum::node::returns_within;

TEST(ReturnsWithin, WorkThatReturnsIsDoneWhenItSaysSo) {
  std::atomic<int> runs{0};
  // The limit is far beyond the work: only a stalled machine could miss it.
  EXPECT_TRUE(returns_within([&] { ++runs; }, 60.0));
  EXPECT_EQ(runs.load(), 1);  // joined: its effect is there
}

TEST(ReturnsWithin, WorkThatHangsIsLeftRunningAndTheCallerGoesOn) {
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  auto finished = std::make_shared<std::atomic<bool>>(false);
  // Blocked until the test releases it: it cannot return within the limit.
  EXPECT_FALSE(returns_within(
      [released, finished] {
        released.wait();
        finished->store(true);
      },
      0.05));
  EXPECT_FALSE(finished->load());
  release.set_value();  // the left thread ends, holding only its own copies
}

}  // namespace
