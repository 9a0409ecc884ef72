// The launcher's part of the end-to-end run: continuum-launch with the real
// continuum-sim, -agent and -monitor over real DDS. Whether the flight meets
// its constraints is the lead's e2e test; here: the launcher's contract around
// a real team (result JSON, clean exits, signals, no process left behind).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/prctl.h>
#include <sys/wait.h>

#include <nlohmann/json.hpp>
#include <thread>

#include "launch_helper.hpp"
#include "process.hpp"

namespace cl = continuum::launch;
using continuum::launch::test::Launch;
using namespace std::chrono_literals;
using ::testing::HasSubstr;

namespace {

const std::string kConfig = std::string(CONTINUUM_SOURCE_DIR) + "/config/single_square.yaml";

nlohmann::json parse(const Launch& l) {
  try {
    return nlohmann::json::parse(l.out);
  } catch (const std::exception& e) {
    ADD_FAILURE() << "stdout is not one JSON object: " << e.what() << "\n" << l.out;
    return nullptr;
  }
}

// Reaps every descendant that was re-parented to this (subreaper) process;
// true when none is left before the deadline.
bool reap_all_orphans(cl::Clock::duration limit) {
  const auto deadline = cl::Clock::now() + limit;
  while (cl::Clock::now() < deadline) {
    int st = 0;
    const pid_t r = waitpid(-1, &st, WNOHANG);
    if (r < 0 && errno == ECHILD) return true;
    if (r == 0) std::this_thread::sleep_for(10ms);
  }
  return false;
}

}  // namespace

TEST(LaunchE2e, SingleVehicleFlightEndsCleanly) {
  Launch l({kConfig, "--json", "--timeout", "300"}, {});
  const auto st = l.finish(320s);
  const auto j = parse(l);
  ASSERT_TRUE(j.is_object()) << l.err;
  EXPECT_EQ(j.at("outcome"), "flight_ended") << l.err;
  // The verdict is the monitor's: held (0) or violated (1), and the same here.
  ASSERT_EQ(st.kind, cl::ExitStatus::Kind::kExited) << st.describe();
  EXPECT_TRUE(st.code == 0 || st.code == 1) << st.describe() << "\n" << l.err;
  EXPECT_EQ(j.at("exit_status"), st.code);
  EXPECT_EQ(j.at("processes").at("monitor"), "exited with status " + std::to_string(st.code));
  EXPECT_EQ(j.at("processes").at("sim"), "exited with status 0");
  EXPECT_EQ(j.at("processes").at("agent 1"), "exited with status 0");
  // The sim's stats and the monitor's summary came through whole.
  EXPECT_TRUE(j.at("sim").is_object());
  EXPECT_EQ(j.at("sim_time_s"), j.at("sim").at("sim_time_s"));
  EXPECT_GT(j.at("sim_time_s").get<double>(),
            j.at("mission").at("mission_start_time_s").get<double>());
  EXPECT_TRUE(j.at("monitor").is_object());
  EXPECT_EQ(j.at("agents"), j.at("monitor").at("agents"));
  EXPECT_TRUE(j.at("agents").contains("1"));
  // The real agent's --matched-file and the monitor's --ready-file end the startup.
  EXPECT_THAT(l.err, HasSubstr("continuum-launch: 1/1 agents up, 1/1 matched, the monitor ready "
                               "after "));
  const auto& up = j.at("startup");
  EXPECT_LE(up.at("all_up_s").get<double>(), up.at("all_matched_s").get<double>());
  EXPECT_LE(up.at("all_matched_s").get<double>(), up.at("ready_s").get<double>());
  EXPECT_EQ(up.at("restarts"), 0);  // unsecured: never
  // The domain is free again once the launcher is gone.
  const int domain = j.at("domain");
  EXPECT_TRUE(cl::DomainLock::try_acquire(domain)) << "domain " << domain << " still locked";
}

TEST(LaunchE2e, CtrlCStopsTheRealTeam) {
  ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  Launch l({kConfig, "--json", "--realtime"}, {});  // real time: still flying when signalled
  ASSERT_TRUE(l.wait_for_stderr("mission start at", 30s)) << l.err;
  std::this_thread::sleep_for(1s);  // let the team get into its stride
  ::kill(l.pid(), SIGINT);
  EXPECT_EQ(l.finish(60s).describe(), "exited with status 130") << l.err;
  const auto j = parse(l);
  ASSERT_TRUE(j.is_object());
  EXPECT_EQ(j.at("outcome"), "interrupted");
  EXPECT_EQ(j.at("processes").at("sim"), "exited with status 0");
  EXPECT_EQ(j.at("processes").at("agent 1"), "exited with status 0");
  EXPECT_EQ(j.at("processes").at("monitor"), "exited with status 3");
  EXPECT_TRUE(reap_all_orphans(10s));
}

TEST(LaunchE2e, SigkillOfTheLauncherLeavesNoRealProcessBehind) {
  ASSERT_EQ(prctl(PR_SET_CHILD_SUBREAPER, 1), 0);
  // A killed launcher cannot remove its temp dir: keep it inside ours.
  cl::TempDir tmp("test-launch-e2e");
  Launch l({kConfig, "--json", "--realtime"}, {"TMPDIR=" + tmp.path()});
  ASSERT_TRUE(l.wait_for_stderr("mission start at", 30s)) << l.err;
  std::this_thread::sleep_for(1s);
  ::kill(l.pid(), SIGKILL);
  EXPECT_EQ(l.finish(30s).describe(), "killed by SIGKILL");
  // Sim, agent and monitor were re-parented to us; PDEATHSIG must end them all.
  EXPECT_TRUE(reap_all_orphans(20s)) << "a team process outlived the launcher";
}
