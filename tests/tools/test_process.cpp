// Process management of continuum-launch, driven with /bin/sh children.
#include "process.hpp"

#include <fcntl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <regex>
#include <set>
#include <sstream>
#include <thread>

namespace cl = continuum::launch;
namespace fs = std::filesystem;
using namespace std::chrono_literals;
using ::testing::HasSubstr;

namespace {

cl::SpawnOptions sh(const std::string& name, const std::string& script) {
  return {name, {"/bin/sh", "-c", script}, {}};
}

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// A file the Team writes its children's lines to.
struct Sink {
  cl::TempDir dir{"test-process"};
  std::string path = dir.path() + "/out.txt";
  cl::Fd fd{::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0600)};
  std::string text() const { return slurp(path); }
};

// Steps the team until every child has ended (bounded, so a bug fails instead of hanging).
void run_to_end(cl::Team& team) {
  const auto deadline = cl::Clock::now() + 10s;
  auto running = [&] {
    for (auto& c : team.children())
      if (c->running()) return true;
    return false;
  };
  while (running() && cl::Clock::now() < deadline) (void)team.step(100ms);
  ASSERT_FALSE(running());
}

bool process_gone(pid_t pid) { return ::kill(pid, 0) != 0 && errno == ESRCH; }

}  // namespace

TEST(LaunchExitStatus, DescribesExitsAndSignals) {
  EXPECT_EQ(cl::ExitStatus::exited(0).describe(), "exited with status 0");
  EXPECT_EQ(cl::ExitStatus::exited(1).describe(), "exited with status 1");
  EXPECT_EQ(cl::ExitStatus::signaled(SIGSEGV).describe(), "killed by SIGSEGV");
  EXPECT_EQ(cl::ExitStatus{}.describe(), "running");
  EXPECT_TRUE(cl::ExitStatus::exited(0).success());
  EXPECT_FALSE(cl::ExitStatus::exited(3).success());
  EXPECT_FALSE(cl::ExitStatus::signaled(SIGTERM).success());
  EXPECT_EQ(cl::signal_name(SIGKILL), "SIGKILL");
  EXPECT_EQ(cl::signal_name(SIGINT), "SIGINT");
  EXPECT_EQ(cl::signal_name(SIGRTMIN + 3), "signal " + std::to_string(SIGRTMIN + 3));
}

TEST(LaunchChild, ReportsExitStatusAndSignal) {
  Sink sink;
  cl::Team team(sink.fd.get(), sink.fd.get());
  auto& ok = team.spawn(sh("ok", "exit 0"));
  auto& bad = team.spawn(sh("bad", "exit 7"));
  auto& segv = team.spawn(sh("segv", "kill -SEGV $$"));
  run_to_end(team);
  EXPECT_EQ(ok.status().describe(), "exited with status 0");
  EXPECT_EQ(bad.status().describe(), "exited with status 7");
  EXPECT_EQ(segv.status().kind, cl::ExitStatus::Kind::kSignaled);
  EXPECT_EQ(segv.status().signal, SIGSEGV);
  EXPECT_THAT(segv.status().describe(), HasSubstr("killed by SIGSEGV"));
}

// A child that sleeps ten times waits ten times at least: each wait is a
// voluntary context switch in its rusage.
TEST(LaunchChild, UsageCountsTheChildsWaits) {
  Sink sink;
  cl::Team team(sink.fd.get(), sink.fd.get());
  auto& sleeper = team.spawn(sh("sleeper", "for i in 1 2 3 4 5 6 7 8 9 10; do sleep 0.01; done"));
  run_to_end(team);
  EXPECT_GE(sleeper.usage().voluntary_switches, 10);
}

TEST(LaunchChild, SpawnOfMissingExecutableThrows) {
  try {
    (void)cl::Child::spawn({"ghost", {"/nonexistent/continuum-ghost"}, {}});
    FAIL() << "no exception";
  } catch (const cl::SpawnError& e) {
    EXPECT_THAT(e.what(), HasSubstr("/nonexistent/continuum-ghost"));
    EXPECT_THAT(e.what(), HasSubstr("No such file or directory"));
  }
  EXPECT_THROW((void)cl::Child::spawn({"empty", {}, {}}), cl::SpawnError);
}

TEST(LaunchChild, EnvironmentOverridesAndInherits) {
  ::setenv("CONTINUUM_TEST_INHERITED", "kept", 1);
  ::setenv("CONTINUUM_TEST_REPLACED", "old", 1);
  Sink sink;
  cl::Team team(sink.fd.get(), sink.fd.get());
  auto opts =
      sh("env", "echo \"$CONTINUUM_TEST_INHERITED $CONTINUUM_TEST_REPLACED $CONTINUUM_NEW\"");
  opts.env = {"CONTINUUM_TEST_REPLACED=new", "CONTINUUM_NEW=x=y"};
  team.spawn(opts);
  run_to_end(team);
  EXPECT_EQ(sink.text(), "[env] kept new x=y\n");
}

TEST(LaunchChild, StartsWithEmptySignalMaskAndDefaultDispositions) {
  cl::SignalWatch watch({SIGINT, SIGTERM});
  struct sigaction ign {};
  ign.sa_handler = SIG_IGN;
  struct sigaction old {};
  sigaction(SIGPIPE, &ign, &old);
  Sink sink;
  cl::Team team(sink.fd.get(), sink.fd.get());
  team.spawn(sh("mask", "grep -E '^Sig(Blk|Ign)' /proc/self/status"));
  run_to_end(team);
  sigaction(SIGPIPE, &old, nullptr);
  const std::string out = sink.text();
  EXPECT_THAT(out, HasSubstr("[mask] SigBlk:\t0000000000000000\n"));
  // SIGPIPE is bit 13 (value 0x1000); the child must not inherit our SIG_IGN.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(out, m, std::regex("SigIgn:\\t([0-9a-f]+)")));
  EXPECT_EQ(std::stoull(m[1].str(), nullptr, 16) & (1ull << (SIGPIPE - 1)), 0u);
}

TEST(LaunchChild, DestructorKillsAndReapsARunningChild) {
  pid_t pid = -1;
  {
    auto c = cl::Child::spawn(sh("sleeper", "exec sleep 100"));
    pid = c.pid();
    ASSERT_TRUE(c.running());
    auto moved = std::move(c);  // the moved-from object must not kill it
    EXPECT_EQ(::kill(pid, 0), 0);
  }
  // Reaped, not a zombie: the pid no longer exists at all.
  EXPECT_TRUE(process_gone(pid));
}

TEST(LaunchChild, DeathSignalStopsChildrenOfAKilledParent) {
  // This process adopts orphans, so it can tell "killed" from "orphaned".
  ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  int report[2];
  ASSERT_EQ(pipe(report), 0);
  const pid_t middle = fork();
  ASSERT_GE(middle, 0);
  if (middle == 0) {
    auto c = cl::Child::spawn(sh("orphan", "exec sleep 100"));
    const pid_t p = c.pid();
    (void)!write(report[1], &p, sizeof p);
    pause();
    _exit(0);
  }
  close(report[1]);
  pid_t grandchild = -1;
  ASSERT_EQ(read(report[0], &grandchild, sizeof grandchild),
            static_cast<ssize_t>(sizeof grandchild));
  close(report[0]);
  ::kill(middle, SIGKILL);
  int st = 0;
  ASSERT_EQ(waitpid(middle, &st, 0), middle);
  // The grandchild is now ours; PR_SET_PDEATHSIG must have sent it SIGTERM.
  pid_t r = 0;
  const auto deadline = cl::Clock::now() + 5s;
  while ((r = waitpid(grandchild, &st, WNOHANG)) == 0 && cl::Clock::now() < deadline)
    std::this_thread::sleep_for(5ms);
  if (r == 0) ::kill(grandchild, SIGKILL), waitpid(grandchild, &st, 0);
  ASSERT_EQ(r, grandchild);
  ASSERT_TRUE(WIFSIGNALED(st));
  EXPECT_EQ(WTERMSIG(st), SIGTERM);
}

TEST(LaunchLinePrefixer, HoldsPartialLinesUntilTheyEnd) {
  cl::LinePrefixer p("[a] ");
  EXPECT_EQ(p.feed("hel"), "");
  EXPECT_TRUE(p.pending());
  EXPECT_EQ(p.feed("lo\nwor"), "[a] hello\n");
  EXPECT_EQ(p.feed("ld\n\nx\n"), "[a] world\n[a] \n[a] x\n");
  EXPECT_FALSE(p.pending());
  EXPECT_EQ(p.feed("tail"), "");
  EXPECT_EQ(p.finish(), "[a] tail\n");
  EXPECT_EQ(p.finish(), "");
}

TEST(LaunchLinePrefixer, CutsLinesThatNeverEnd) {
  cl::LinePrefixer p("> ", 4);
  EXPECT_EQ(p.feed("abcdefghij"), "> abcd\n> efgh\n");
  EXPECT_EQ(p.feed("k\n"), "> ijk\n");
}

TEST(LaunchLinePrefixer, RandomChunkingGivesTheSameLines) {
  std::mt19937_64 rng(20240607);
  std::string text;
  std::string expected;
  for (int i = 0; i < 500; ++i) {
    std::string line(rng() % 40, static_cast<char>('a' + i % 26));
    text += line + "\n";
    expected += "[x] " + line + "\n";
  }
  for (int trial = 0; trial < 20; ++trial) {
    cl::LinePrefixer p("[x] ");
    std::string out;
    for (std::size_t pos = 0; pos < text.size();) {
      const std::size_t n = std::min<std::size_t>(1 + rng() % 50, text.size() - pos);
      out += p.feed(std::string_view(text).substr(pos, n));
      pos += n;
    }
    out += p.finish();
    ASSERT_EQ(out, expected) << "trial " << trial;
  }
}

TEST(LaunchTeam, TwoNoisyChildrenNeverInterleavePartialLines) {
  Sink sink;
  cl::Team team(sink.fd.get(), sink.fd.get());
  // Every line is written in three separate writes, with stderr lines mixed in.
  const int kLines = 400;
  for (const char* who : {"a", "b"}) {
    const std::string w = who;
    team.spawn(sh(w, "i=0; while [ $i -lt " + std::to_string(kLines) + " ]; do printf '" + w +
                         "-%d-' $i; printf 'middle-'; printf 'end\\n'; "
                         "printf 'err-" +
                         w + "-%d\\n' $i >&2; i=$((i+1)); done"));
  }
  run_to_end(team);
  std::istringstream in(sink.text());
  std::map<std::string, int> next_out, next_err;
  const std::regex out_line(R"(\[(a|b)\] (a|b)-(\d+)-middle-end)");
  const std::regex err_line(R"(\[(a|b)\] err-(a|b)-(\d+))");
  int lines = 0;
  for (std::string line; std::getline(in, line); ++lines) {
    std::smatch m;
    if (std::regex_match(line, m, out_line)) {
      ASSERT_EQ(m[1], m[2]) << line;
      ASSERT_EQ(std::stoi(m[3]), next_out[m[1]]++) << line;
    } else if (std::regex_match(line, m, err_line)) {
      ASSERT_EQ(m[1], m[2]) << line;
      ASSERT_EQ(std::stoi(m[3]), next_err[m[1]]++) << line;
    } else {
      FAIL() << "mangled line: '" << line << "'";
    }
  }
  EXPECT_EQ(lines, 4 * kLines);
  EXPECT_EQ(next_out["a"], kLines);
  EXPECT_EQ(next_out["b"], kLines);
}

TEST(LaunchTeam, StdoutAndStderrGoToTheirOwnSinks) {
  Sink out, err;
  cl::Team team(out.fd.get(), err.fd.get());
  team.spawn(sh("agent 3", "echo to-out; echo to-err >&2; printf 'no newline'"));
  run_to_end(team);
  EXPECT_EQ(out.text(), "[agent 3] to-out\n[agent 3] no newline\n");
  EXPECT_EQ(err.text(), "[agent 3] to-err\n");
}

TEST(LaunchTeam, LastWordsArePrintedBeforeTheExitIsReported) {
  Sink sink;
  cl::Team team(sink.fd.get(), sink.fd.get());
  auto& c = team.spawn(sh("dying", "echo last words; exit 3"));
  const auto deadline = cl::Clock::now() + 5s;
  cl::Team::Events ev;
  while (ev.exited.empty() && cl::Clock::now() < deadline) ev = team.step(100ms);
  ASSERT_EQ(ev.exited.size(), 1u);
  EXPECT_EQ(ev.exited[0], &c);
  EXPECT_EQ(sink.text(), "[dying] last words\n");
  EXPECT_EQ(c.status().describe(), "exited with status 3");
}

TEST(LaunchTeam, StopWaitsForCleanExitsAndKillsStragglers) {
  Sink sink;
  cl::Team team(sink.fd.get(), sink.fd.get());
  // `exec sleep` lets the shell die on TERM's default action only if it is not
  // trapped; the polite one traps it and exits 0, the stubborn one ignores it.
  auto& polite = team.spawn(
      sh("polite", "trap 'echo bye; exit 0' TERM; echo up; while :; do sleep 0.01; done"));
  auto& stubborn =
      team.spawn(sh("stubborn", "trap '' TERM; echo up; while :; do sleep 0.01; done"));
  // Both must have installed their traps before we signal.
  const auto deadline = cl::Clock::now() + 5s;
  while (sink.text() != "[polite] up\n[stubborn] up\n" &&
         sink.text() != "[stubborn] up\n[polite] up\n" && cl::Clock::now() < deadline)
    (void)team.step(20ms);
  const auto t0 = cl::Clock::now();
  team.stop({&polite, &stubborn}, SIGTERM, 300ms);
  EXPECT_GE(cl::Clock::now() - t0, 300ms);  // it did wait for the stubborn one
  EXPECT_EQ(polite.status().describe(), "exited with status 0");
  EXPECT_EQ(stubborn.status().describe(), "killed by SIGKILL");
  EXPECT_THAT(sink.text(), HasSubstr("[polite] bye\n"));
}

TEST(LaunchTeam, WaitAllStopsEarlyWhenTheSignalCallbackSaysSo) {
  cl::SignalWatch watch({SIGUSR1});
  Sink sink;
  cl::Team team(sink.fd.get(), sink.fd.get());
  auto& c = team.spawn(sh("sleeper", "exec sleep 100"));
  ::kill(::getpid(), SIGUSR1);
  std::vector<int> seen;
  const auto got = team.wait_all({&c}, cl::Clock::now() + 60s, &watch, [&](int s) {
    seen.push_back(s);
    return true;
  });
  EXPECT_EQ(got, std::vector<int>{SIGUSR1});
  EXPECT_EQ(seen, std::vector<int>{SIGUSR1});
  EXPECT_EQ(c.status().describe(), "killed by SIGKILL");
}

TEST(LaunchSignalWatch, DeliversBlockedSignalsThroughItsFd) {
  cl::SignalWatch watch({SIGUSR2});
  EXPECT_TRUE(watch.take().empty());
  ::kill(::getpid(), SIGUSR2);
  EXPECT_EQ(watch.take(), std::vector<int>{SIGUSR2});
  EXPECT_TRUE(watch.take().empty());
}

TEST(LaunchDomainLock, ProbeOrderIsARepeatablePermutation) {
  const auto a = cl::domain_probe_order(1234, 1, 232);
  ASSERT_EQ(a.size(), 232u);
  EXPECT_EQ(std::set<int>(a.begin(), a.end()).size(), 232u);
  EXPECT_EQ(*std::min_element(a.begin(), a.end()), 1);
  EXPECT_EQ(*std::max_element(a.begin(), a.end()), 232);
  EXPECT_EQ(a, cl::domain_probe_order(1234, 1, 232));
  EXPECT_NE(a, cl::domain_probe_order(1235, 1, 232));
  EXPECT_TRUE(cl::domain_probe_order(1, 5, 4).empty());
}

TEST(LaunchDomainLock, AnIdIsHeldByOneOwnerAtATime) {
  cl::TempDir dir("test-domains");
  {
    auto first = cl::DomainLock::try_acquire(17, dir.path());
    ASSERT_TRUE(first);
    EXPECT_EQ(first->id(), 17);
    EXPECT_EQ(first->path(), dir.path() + "/17.lock");
    EXPECT_FALSE(cl::DomainLock::try_acquire(17, dir.path()));
    EXPECT_TRUE(cl::DomainLock::try_acquire(18, dir.path()));
  }
  EXPECT_TRUE(cl::DomainLock::try_acquire(17, dir.path()));
}

TEST(LaunchDomainLock, AcquireAnyHandsOutDistinctIdsUntilNoneIsLeft) {
  cl::TempDir dir("test-domains");
  std::vector<cl::DomainLock> held;
  std::set<int> ids;
  for (int i = 0; i < 5; ++i) {
    // The same seed every time: each call must skip what the earlier ones hold.
    auto l = cl::DomainLock::acquire_any(99, dir.path(), 1, 5);
    ASSERT_TRUE(l);
    ids.insert(l->id());
    held.push_back(std::move(*l));
  }
  EXPECT_EQ(ids, (std::set<int>{1, 2, 3, 4, 5}));
  EXPECT_FALSE(cl::DomainLock::acquire_any(99, dir.path(), 1, 5));
}

TEST(LaunchDomainLock, TwoProcessesNeverGetTheSameId) {
  cl::TempDir dir("test-domains");
  int report[2], release[2];
  ASSERT_EQ(pipe(report), 0);
  ASSERT_EQ(pipe(release), 0);
  const pid_t other = fork();
  ASSERT_GE(other, 0);
  if (other == 0) {
    close(report[0]);
    close(release[1]);
    auto l = cl::DomainLock::acquire_any(7, dir.path());
    const int id = l ? l->id() : -1;
    (void)!write(report[1], &id, sizeof id);
    char c;
    (void)!read(release[0], &c, 1);
    _exit(0);
  }
  close(report[1]);
  close(release[0]);
  int other_id = 0;
  ASSERT_EQ(read(report[0], &other_id, sizeof other_id), static_cast<ssize_t>(sizeof other_id));
  auto mine = cl::DomainLock::acquire_any(7, dir.path());  // same seed, same first choice
  ASSERT_TRUE(mine);
  EXPECT_GE(other_id, 1);
  EXPECT_NE(mine->id(), other_id);
  EXPECT_EQ(other_id, cl::domain_probe_order(7, 1, 232)[0]);
  EXPECT_EQ(mine->id(), cl::domain_probe_order(7, 1, 232)[1]);
  close(release[1]);
  int st = 0;
  waitpid(other, &st, 0);
  close(report[0]);
}

TEST(LaunchDomainLock, ChildrenKeepTheDomainUntilTheyAreGone) {
  cl::TempDir dir("test-domains");
  std::optional<cl::Child> child;
  {
    auto l = cl::DomainLock::try_acquire(5, dir.path());
    ASSERT_TRUE(l);
    child.emplace(cl::Child::spawn(sh("holder", "exec sleep 100")));
  }
  EXPECT_FALSE(cl::DomainLock::try_acquire(5, dir.path()));
  child.reset();
  EXPECT_TRUE(cl::DomainLock::try_acquire(5, dir.path()));
}

TEST(LaunchTempDir, IsPrivateAndRemovedWithItsContents) {
  std::string path;
  {
    cl::TempDir d("test-tempdir");
    path = d.path();
    ASSERT_TRUE(fs::is_directory(path));
    EXPECT_EQ(fs::status(path).permissions() & fs::perms::all, fs::perms::owner_all);
    std::ofstream(path + "/x.json") << "{}";
    fs::create_directory(path + "/sub");
  }
  EXPECT_FALSE(fs::exists(path));
}
