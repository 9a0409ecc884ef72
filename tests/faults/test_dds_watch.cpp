// Fault detection by DDS itself (docs/reliability.md): a DEADLINE on a
// periodic stream is reported every period its writer stays silent, and only
// the same deadline on both ends matches; a process's liveliness token is
// reported lost within its lease after a kill -9, with other processes on the
// domain still asserting theirs (what Fast DDS 2.9.1's AUTOMATIC liveliness
// got wrong, eProsima/Fast-DDS#4373).
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>

#include "agent_harness.hpp"
#include "continuum/dds/alive.hpp"

using namespace std::chrono_literals;
namespace ft = continuum::faults_test;
namespace cdds = continuum::dds;
namespace msg = continuum::msg;

namespace {

using Clock = std::chrono::steady_clock;
using CmdWriter = cdds::Writer<msg::MotorCommand, msg::MotorCommandPubSubType>;
using CmdReader = cdds::Reader<msg::MotorCommand, msg::MotorCommandPubSubType>;

void write_for(CmdWriter& w, std::chrono::milliseconds how_long) {
  const auto end = Clock::now() + how_long;
  msg::MotorCommand m;
  while (Clock::now() < end) {
    m.tick(m.tick() + 1);
    w.write(m);
    std::this_thread::sleep_for(10ms);
  }
}

}  // namespace

TEST(DdsWatch, ADeadlineMissIsReportedEveryPeriodWhileTheWriterIsSilent) {
  ft::DdsFixture fx;
  constexpr double kDeadline_s = 0.1;
  std::atomic<int> misses{0};
  CmdWriter w(fx.participant(), "test/deadline", cdds::Qos::kStream, cdds::Watch{kDeadline_s, {}});
  CmdReader r(
      fx.participant(), "test/deadline", cdds::Qos::kStream, [](const msg::MotorCommand&) {},
      cdds::Watch{kDeadline_s, [&] { misses.fetch_add(1); }});
  ASSERT_TRUE(ft::wait_matched(w));
  write_for(w, 500ms);  // 100 Hz against a 10 Hz deadline
  EXPECT_EQ(misses.load(), 0);
  std::this_thread::sleep_for(1000ms);  // silent for ten deadlines
  const int silent = misses.load();
  std::printf("silent 1.0 s with a %.1f s deadline: %d misses reported\n", kDeadline_s, silent);
  EXPECT_GE(silent, 7);
  EXPECT_LE(silent, 11);
  write_for(w, 500ms);
  EXPECT_LE(misses.load() - silent, 1);  // at most the one in progress when writing resumed
  EXPECT_EQ(r.deadlines_missed(), static_cast<std::uint64_t>(misses.load()));
}

TEST(DdsWatch, ADifferentDeadlineNeverMatchesAndSaysSo) {
  ft::DdsFixture fx;
  testing::internal::CaptureStderr();
  CmdWriter w(fx.participant(), "test/offered", cdds::Qos::kStream, cdds::Watch{0.2, {}});
  // Requesting a shorter deadline than offered: incompatible. Longer: fine.
  CmdReader strict(
      fx.participant(), "test/offered", cdds::Qos::kStream, [](const msg::MotorCommand&) {},
      cdds::Watch{0.1, {}});
  CmdReader lenient(
      fx.participant(), "test/offered", cdds::Qos::kStream, [](const msg::MotorCommand&) {},
      cdds::Watch{0.3, {}});
  EXPECT_TRUE(ft::wait_matched(lenient));
  std::this_thread::sleep_for(500ms);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(strict.matched(), 0);
  EXPECT_EQ(w.matched(), 1);
  EXPECT_NE(err.find("DDS reader on test/offered cannot match a writer: its DEADLINE QoS policy"),
            std::string::npos)
      << err;
}

// Three real agent processes hold their tokens (they wait for a simulator
// that never comes); one is killed. Its watcher hears of it within the lease,
// the other two stay alive.
TEST(DdsWatch, AKilledAgentsTokenIsLostWithinItsLeaseOthersStayAlive) {
  ft::DdsFixture fx;
  const std::string cfg = fx.config("team.yaml", {});
  const double lease_s = continuum::FaultParams{}.liveliness_lease_s;
  const std::string d = std::to_string(fx.domain());
  std::vector<std::unique_ptr<ft::Proc>> agents;
  std::vector<std::unique_ptr<cdds::AliveWatch>> watches;
  std::mutex m;
  std::map<int, Clock::time_point> lost_at;
  for (int id = 1; id <= 3; ++id) {
    watches.push_back(std::make_unique<cdds::AliveWatch>(fx.participant(), cdds::topics::alive(id),
                                                         lease_s, [&, id](bool alive) {
                                                           std::lock_guard<std::mutex> lock(m);
                                                           if (!alive)
                                                             lost_at.emplace(id, Clock::now());
                                                         }));
    agents.push_back(std::make_unique<ft::Proc>(
        std::vector<std::string>{fx.bin("continuum-agent"), "--id", std::to_string(id), "--config",
                                 cfg, "--domain", d},
        fx.path("agent" + std::to_string(id) + ".err")));
  }
  const auto give_up = Clock::now() + 20s;
  auto all_alive = [&] {
    for (const auto& w : watches)
      if (!w->alive()) return false;
    return true;
  };
  while (!all_alive() && Clock::now() < give_up) std::this_thread::sleep_for(10ms);
  ASSERT_TRUE(all_alive()) << agents[0]->err();
  std::this_thread::sleep_for(1s);  // several leases alive: no false loss
  {
    std::lock_guard<std::mutex> lock(m);
    EXPECT_TRUE(lost_at.empty());
  }
  const auto killed = Clock::now();
  agents[0]->signal(SIGKILL);
  while (Clock::now() < killed + 3s) std::this_thread::sleep_for(10ms);
  std::lock_guard<std::mutex> lock(m);
  ASSERT_TRUE(lost_at.count(1)) << "agent 1's token was never reported lost";
  const double after_s = std::chrono::duration<double>(lost_at[1] - killed).count();
  std::printf("agent 1 SIGKILL -> its token reported lost after %.3f s (lease %.3f s)\n", after_s,
              lease_s);
  // Its last assertion was up to lease/3 before the kill.
  EXPECT_GE(after_s, lease_s - lease_s / 3.0 - 0.05);
  EXPECT_LE(after_s, lease_s + 0.4);
  EXPECT_EQ(lost_at.count(2), 0u);
  EXPECT_EQ(lost_at.count(3), 0u);
  EXPECT_TRUE(watches[1]->alive() && watches[2]->alive());
}

// A reliable writer whose reader's process was killed: Fast DDS keeps that
// reader matched until its participant's lease expires (3 s in the localhost
// profile), and the writer must not block on it meanwhile (states at 60 Hz
// times a lockstep speed-up fill 512 samples in under 2 s).
TEST(DdsWatch, AReaderInAKilledProcessDoesNotBlockAWriter) {
  ft::DdsFixture fx;
  // Follower 4 in local mode reads agent 1's states (an in-neighbour).
  const std::string cfg = fx.config("local.yaml", {"team.follower_mode=local"});
  using StateWriter = cdds::Writer<msg::AgentState, msg::AgentStatePubSubType>;
  StateWriter w(fx.participant(), cdds::topics::state(1), cdds::Qos::kLossless,
                cdds::Watch{continuum::deadline_s(continuum::FaultParams{}, 60.0), {}});
  ft::Proc agent({fx.bin("continuum-agent"), "--id", "4", "--config", cfg, "--domain",
                  std::to_string(fx.domain())},
                 fx.path("agent.err"));
  ASSERT_TRUE(ft::wait_matched(w)) << agent.err();
  agent.signal(SIGKILL);
  agent.wait(5.0);
  msg::AgentState s;
  s.id(1);
  double slowest_s = 0.0;
  int refused = 0;
  const auto start = Clock::now();
  for (int i = 0; i < 2000; ++i) {
    s.tick(static_cast<std::uint64_t>(i));
    const auto t0 = Clock::now();
    if (!w.write(s)) ++refused;
    slowest_s = std::max(slowest_s, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  const double total_s = std::chrono::duration<double>(Clock::now() - start).count();
  std::printf("2000 states to a killed reader (still matched: %d): %.3f s, slowest write %.4f s\n",
              w.matched(), total_s, slowest_s);
  EXPECT_EQ(refused, 0);
  EXPECT_LT(slowest_s, 0.1);  // a blocked write waits max_blocking_time, 1 s
  EXPECT_LT(total_s, 2.5);    // before the lease could have unmatched it
}
