// The launcher's startup progress (tools/launch/startup.hpp) with fabricated
// states and wall times: the counts, the missing list and when a line is due.
#include "startup.hpp"

#include "launcher.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <thread>

namespace cl = continuum::launch;
using cl::AgentStage;
using ::testing::HasSubstr;
using ::testing::Not;

namespace {

// Agents 1..n, all matched, the monitor ready.
cl::StartupState team(int n) {
  cl::StartupState s;
  for (int id = 1; id <= n; ++id) s.agents.push_back({id, AgentStage::kMatched, {}});
  s.monitor = {0, AgentStage::kMatched, {}};
  return s;
}

void set(cl::StartupState& s, std::initializer_list<int> ids, AgentStage stage,
         const std::string& exit = {}) {
  for (int id : ids) s.agents[static_cast<std::size_t>(id - 1)] = {id, stage, exit};
}

}  // namespace

TEST(StartupProgress, FortyAgentsOnOneReadableLine) {
  cl::StartupState s = team(40);
  set(s, {4, 7, 12}, AgentStage::kUp);
  set(s, {19}, AgentStage::kNotStarted);
  set(s, {23}, AgentStage::kExited, "exited with status 1");
  s.monitor.stage = AgentStage::kUp;
  cl::StartupProgress p;
  const auto line = p.update(2.3, s);
  ASSERT_TRUE(line);
  EXPECT_EQ(*line,
            "38/40 agents up, 35/40 matched after 2.3 s; waiting for 4 7 12 (not matched), 19 "
            "(not started), 23 (exited with status 1), the monitor (not matched)");
  EXPECT_EQ(line->find('\n'), std::string::npos);
}

TEST(StartupProgress, AHundredAgentsListAtMostTheCapThenHowManyMore) {
  cl::StartupState s = team(100);
  for (int id = 1; id <= 100; ++id)
    if (id % 2 == 0) set(s, {id}, AgentStage::kUp);
  set(s, {91, 93, 95}, AgentStage::kNotStarted);
  cl::StartupProgress p;  // 12 ids at most
  const auto line = p.update(0.0, s);
  ASSERT_TRUE(line);
  EXPECT_EQ(*line,
            "97/100 agents up, 47/100 matched after 0.0 s; waiting for 2 4 6 8 10 12 14 16 18 20 "
            "22 24 ... and 38 more (not matched), 3 more (not started)");
  // The final line names every missing agent.
  const std::string last = p.finish(60.0, s);
  EXPECT_THAT(last, HasSubstr("after 60.0 s; missing 2 4 6 "));
  EXPECT_THAT(last, HasSubstr(" 96 98 100 (not matched), 91 93 95 (not started)"));
  EXPECT_THAT(last, Not(HasSubstr("more")));
}

TEST(StartupProgress, ExitedAgentsAreGroupedByHowTheyEnded) {
  cl::StartupState s = team(6);
  set(s, {2, 5}, AgentStage::kExited, "killed by SIGSEGV");
  set(s, {3}, AgentStage::kExited, "exited with status 2");
  EXPECT_EQ(cl::missing_list(s, 0), "2 5 (killed by SIGSEGV), 3 (exited with status 2)");
  s.monitor = {0, AgentStage::kExited, "exited with status 3"};
  EXPECT_EQ(cl::missing_list(s, 1),
            "2 ... and 1 more (killed by SIGSEGV), 1 more (exited with status 2), the monitor "
            "(exited with status 3)");
}

TEST(StartupProgress, OnlyTheMonitorMissing) {
  cl::StartupState s = team(5);
  s.monitor.stage = AgentStage::kUp;
  EXPECT_FALSE(cl::ready(s));
  cl::StartupProgress p;
  EXPECT_EQ(p.update(1.0, s),
            "5/5 agents up, 5/5 matched after 1.0 s; waiting for the monitor (not matched)");
  s.monitor.stage = AgentStage::kMatched;
  EXPECT_TRUE(cl::ready(s));
  EXPECT_EQ(p.finish(1.5, s), "5/5 agents up, 5/5 matched, the monitor ready after 1.5 s");
}

TEST(StartupProgress, PrintsTheFirstStateThenChangesAtMostOncePerSecond) {
  cl::StartupState s = team(3);
  set(s, {1, 2, 3}, AgentStage::kUp);
  cl::StartupProgress p;
  EXPECT_TRUE(p.update(0.0, s));
  EXPECT_FALSE(p.update(0.02, s));  // unchanged
  set(s, {1}, AgentStage::kMatched);
  EXPECT_FALSE(p.update(0.5, s));  // changed, but too soon
  EXPECT_FALSE(p.update(0.98, s));
  const auto at_1 = p.update(1.0, s);  // the change, once a second has passed
  ASSERT_TRUE(at_1);
  EXPECT_THAT(*at_1, HasSubstr("3/3 agents up, 1/3 matched after 1.0 s"));
  set(s, {2}, AgentStage::kMatched);
  set(s, {2}, AgentStage::kUp);  // changed and back: the same as printed
  EXPECT_FALSE(p.update(2.5, s));
  set(s, {2}, AgentStage::kMatched);
  EXPECT_TRUE(p.update(2.5, s));
}

TEST(StartupProgress, AnUnchangedStateIsRepeatedEveryTenSeconds) {
  cl::StartupState s = team(2);
  set(s, {2}, AgentStage::kUp);
  cl::StartupProgress p;
  EXPECT_TRUE(p.update(0.0, s));
  EXPECT_FALSE(p.update(9.9, s));
  EXPECT_TRUE(p.update(10.0, s));
  EXPECT_FALSE(p.update(19.0, s));
  EXPECT_TRUE(p.update(20.5, s));
}

TEST(StartupProgress, TheOptionsSetTheIntervalsAndTheCap) {
  cl::StartupState s = team(4);
  set(s, {1, 2, 3, 4}, AgentStage::kUp);
  cl::StartupProgress p({0.1, 0.5, 2});
  const auto first = p.update(0.0, s);
  ASSERT_TRUE(first);
  EXPECT_THAT(*first, HasSubstr("waiting for 1 2 ... and 2 more (not matched)"));
  set(s, {1}, AgentStage::kMatched);
  EXPECT_FALSE(p.update(0.05, s));
  EXPECT_TRUE(p.update(0.1, s));
  EXPECT_TRUE(p.update(0.6, s));  // unchanged, repeated after 0.5 s
}

TEST(StartupProgress, AReadyStateIsLeftToFinish) {
  cl::StartupState s = team(3);
  cl::StartupProgress p;
  EXPECT_FALSE(p.update(0.0, s));
  EXPECT_EQ(p.finish(0.0, s), "3/3 agents up, 3/3 matched, the monitor ready after 0.0 s");
}

TEST(StartupProgress, RecordsTheFirstTimeEveryAgentWasUpMatchedAndReady) {
  cl::StartupState s = team(3);
  set(s, {1, 2, 3}, AgentStage::kNotStarted);
  s.monitor.stage = AgentStage::kUp;
  cl::StartupProgress p;
  p.update(0.0, s);
  EXPECT_EQ(
      p.json(),
      (nlohmann::json{{"all_up_s", nullptr}, {"all_matched_s", nullptr}, {"ready_s", nullptr}}));
  set(s, {1, 2, 3}, AgentStage::kUp);
  p.update(0.1, s);
  set(s, {1, 2}, AgentStage::kMatched);
  p.update(0.7, s);
  set(s, {3}, AgentStage::kMatched);
  p.update(1.3, s);
  s.monitor.stage = AgentStage::kMatched;
  p.finish(1.9, s);
  set(s, {3}, AgentStage::kUp);  // what happens after does not move them
  p.update(2.5, s);
  EXPECT_EQ(p.all_up_s(), 0.1);
  EXPECT_EQ(p.all_matched_s(), 1.3);
  EXPECT_EQ(p.ready_s(), 1.9);
  EXPECT_EQ(p.json().at("ready_s"), 1.9);
}

TEST(StartupProgress, AGiveUpListsEveryMissingAgent) {
  cl::StartupState s = team(40);
  set(s, {17}, AgentStage::kUp);
  cl::StartupProgress p;
  EXPECT_EQ(p.finish(60.0, s),
            "40/40 agents up, 39/40 matched after 60.0 s; missing 17 (not matched)");
  EXPECT_FALSE(p.ready_s());
  EXPECT_EQ(p.all_up_s(), 60.0);
}

TEST(StartupProgress, TheStageOfAProcess) {
  EXPECT_EQ(cl::startup_of(7, nullptr, true), (cl::AgentStartup{7, AgentStage::kNotStarted, {}}));
  cl::Child running = cl::Child::spawn({"sleeper", {"/bin/sh", "-c", "sleep 30"}, {}});
  EXPECT_EQ(cl::startup_of(1, &running, false).stage, AgentStage::kUp);
  EXPECT_EQ(cl::startup_of(1, &running, true).stage, AgentStage::kMatched);
  cl::Child ended = cl::Child::spawn({"quitter", {"/bin/sh", "-c", "exit 3"}, {}});
  while (!ended.poll()) std::this_thread::sleep_for(std::chrono::milliseconds(2));
  EXPECT_EQ(cl::startup_of(2, &ended, true),
            (cl::AgentStartup{2, AgentStage::kExited, "exited with status 3"}));
}

TEST(StartupTimeout, GrowsWithTheTeamAndDoublesSecured) {
  cl::Options o;
  EXPECT_DOUBLE_EQ(cl::default_startup_timeout_s(o, 5), 65.0);
  EXPECT_DOUBLE_EQ(cl::default_startup_timeout_s(o, 40), 100.0);
  o.secure = true;
  EXPECT_DOUBLE_EQ(cl::default_startup_timeout_s(o, 5), 130.0);
}

TEST(StuckRestarts, AnAgentUnmatchedPastTheLimitIsRestartedAndItsClockStartsAgain) {
  cl::StartupState s = team(5);
  set(s, {4}, AgentStage::kUp);
  cl::StuckRestarts r({10.0, 3});
  EXPECT_THAT(r.due(0.5, s), ::testing::IsEmpty());   // first seen up at 0.5 s
  EXPECT_THAT(r.due(10.5, s), ::testing::IsEmpty());  // exactly the limit: not yet
  EXPECT_THAT(r.due(10.6, s), ::testing::ElementsAre(4));
  EXPECT_EQ(r.restarts(4), 1);
  EXPECT_THAT(r.due(20.0, s), ::testing::IsEmpty());  // 9.4 s since the restart
  EXPECT_THAT(r.due(20.7, s), ::testing::ElementsAre(4));
  EXPECT_EQ(r.total(), 2);
}

TEST(StuckRestarts, MatchedNotStartedAndExitedProcessesAreLeftAlone) {
  cl::StartupState s = team(4);
  set(s, {2}, AgentStage::kNotStarted);
  set(s, {3}, AgentStage::kExited, "exited with status 2");
  cl::StuckRestarts r({1.0, 3});
  r.due(0.0, s);
  EXPECT_THAT(r.due(100.0, s), ::testing::IsEmpty());
  // Not started: its clock starts when it is first up, not at the first call.
  set(s, {2}, AgentStage::kUp);
  EXPECT_THAT(r.due(100.5, s), ::testing::IsEmpty());
  EXPECT_THAT(r.due(101.6, s), ::testing::ElementsAre(2));
}

TEST(StuckRestarts, TheMonitorComesLastAndEachProcessAtMostMaxRestartsTimes) {
  cl::StartupState s = team(3);
  set(s, {1, 3}, AgentStage::kUp);
  s.monitor.stage = AgentStage::kUp;
  cl::StuckRestarts r({2.0, 2});
  r.due(0.0, s);
  EXPECT_THAT(r.due(2.1, s), ::testing::ElementsAre(1, 3, 0));
  EXPECT_THAT(r.due(4.2, s), ::testing::ElementsAre(1, 3, 0));
  EXPECT_THAT(r.due(6.3, s), ::testing::IsEmpty());  // two each: none left
  EXPECT_EQ(r.restarts(0), 2);
  EXPECT_EQ(r.restarts(2), 0);
  EXPECT_EQ(r.total(), 6);
}

TEST(StartupWatch, AReadyTeamEndsTheWaitWithTheLastLine) {
  cl::StartupWatch w(60.0, {10.0, 3});
  const auto step = w.look(3.4, team(3));
  EXPECT_EQ(step.verdict, cl::StartupWatch::Verdict::kReady);
  ASSERT_TRUE(step.line);
  EXPECT_EQ(*step.line, "3/3 agents up, 3/3 matched, the monitor ready after 3.4 s");
  EXPECT_THAT(step.restart, ::testing::IsEmpty());
}

TEST(StartupWatch, GivesUpOnlyOnceTheTimeoutHasPassedNamingEveryMissingAgent) {
  cl::StartupState s = team(3);
  set(s, {2}, AgentStage::kUp);
  cl::StartupWatch w(4.0, {10.0, 0});
  EXPECT_EQ(w.look(0.0, s).verdict, cl::StartupWatch::Verdict::kWaiting);
  EXPECT_EQ(w.look(4.0, s).verdict, cl::StartupWatch::Verdict::kWaiting);  // the limit itself
  const auto step = w.look(4.1, s);
  EXPECT_EQ(step.verdict, cl::StartupWatch::Verdict::kTimedOut);
  ASSERT_TRUE(step.line);
  EXPECT_THAT(*step.line, HasSubstr("; missing 2 (not matched)"));
  EXPECT_DOUBLE_EQ(w.timeout_s(), 4.0);
}

TEST(StartupWatch, RestartsAStuckProcessOnlyWhenRestartsAreAllowed) {
  cl::StartupState s = team(2);
  s.monitor.stage = AgentStage::kUp;
  cl::StartupWatch off(100.0, {1.0, 0});
  cl::StartupWatch on(100.0, {1.0, 3});
  off.look(0.0, s);
  on.look(0.0, s);
  EXPECT_THAT(off.look(1.5, s).restart, ::testing::IsEmpty());
  EXPECT_THAT(on.look(1.5, s).restart, ::testing::ElementsAre(0));
  EXPECT_EQ(on.json().at("restarts"), 1);
  EXPECT_EQ(off.json().at("restarts"), 0);
  EXPECT_TRUE(on.json().at("ready_s").is_null());
}

TEST(StartupWatch, ProgressLinesWhileSpawningFollowTheSameRateLimit) {
  cl::StartupState s = team(2);
  set(s, {1, 2}, AgentStage::kNotStarted);
  s.monitor.stage = AgentStage::kNotStarted;
  cl::StartupWatch w(60.0, {});
  EXPECT_TRUE(w.spawning(0.0, s));
  set(s, {1}, AgentStage::kUp);
  EXPECT_FALSE(w.spawning(0.5, s));  // changed, but within the second
  const auto step = w.look(1.0, s);
  ASSERT_TRUE(step.line);
  EXPECT_THAT(*step.line, HasSubstr("1/2 agents up"));
}

TEST(StopBatches, AHundredAgentsInTensInOrder) {
  const auto b = cl::stop_batches(100, cl::kStopBatch);
  ASSERT_EQ(b.size(), 10u);
  EXPECT_EQ(b.front(), (std::pair<std::size_t, std::size_t>{0, 10}));
  EXPECT_EQ(b.back(), (std::pair<std::size_t, std::size_t>{90, 100}));
  for (std::size_t i = 1; i < b.size(); ++i) EXPECT_EQ(b[i].first, b[i - 1].second);
}

TEST(StopBatches, ARemainderIsTheLastBatchAndZeroMeansAllAtOnce) {
  EXPECT_EQ(cl::stop_batches(5, 10), (std::vector<std::pair<std::size_t, std::size_t>>{{0, 5}}));
  EXPECT_EQ(cl::stop_batches(23, 10),
            (std::vector<std::pair<std::size_t, std::size_t>>{{0, 10}, {10, 20}, {20, 23}}));
  EXPECT_EQ(cl::stop_batches(7, 0), (std::vector<std::pair<std::size_t, std::size_t>>{{0, 7}}));
  EXPECT_TRUE(cl::stop_batches(0, 10).empty());
}
