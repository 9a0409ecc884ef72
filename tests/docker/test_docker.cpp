// The team flown in containers, as a user runs it (docs/deploy.md#tests-in-containers):
// `continuum-launch CONFIG --emit-compose FILE`, then Debian's docker-compose
// against the image the fixture built (tests/docker/docker-fixture). Every
// service is a container of its own on the compose bridge network, DDS over
// UDP. After every run `docker-compose down` must leave no container and no
// network of the run behind, also when the run failed.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "../e2e/run.hpp"

namespace fs = std::filesystem;
using continuum::test::bin;
using continuum::test::run;
using continuum::test::RunResult;
using continuum::test::source;
using json = nlohmann::json;

namespace {

const std::string kCompose = "/usr/bin/docker-compose";

// What the fixture wrote: DOCKER_HOST and DOCKER, or SKIP=<reason>.
std::map<std::string, std::string> fixture_env() {
  std::map<std::string, std::string> env;
  std::ifstream in(std::string(CONTINUUM_DOCKER_STATE) + "/env");
  for (std::string line; std::getline(in, line);)
    if (auto eq = line.find('='); eq != std::string::npos)
      env[line.substr(0, eq)] = line.substr(eq + 1);
  return env;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string l; std::getline(ss, l);) out.push_back(l);
  return out;
}

class Docker : public ::testing::Test {
 protected:
  void SetUp() override {
    auto env = fixture_env();
    if (env.empty()) GTEST_SKIP() << "the docker fixture wrote nothing (run ctest -L docker)";
    if (env.count("SKIP")) GTEST_SKIP() << env["SKIP"];
    docker_ = env["DOCKER"];
    ::setenv("DOCKER_HOST", env["DOCKER_HOST"].c_str(), 1);
    ::setenv("CONTINUUM_IMAGE", CONTINUUM_DOCKER_IMAGE, 1);
    ASSERT_TRUE(fs::exists(kCompose)) << "make deps installs Debian's docker-compose";
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    project_ = "ctest" + std::to_string(::getpid()) + info->name();
    std::transform(project_.begin(), project_.end(), project_.begin(), ::tolower);
    dir_ = fs::temp_directory_path() / project_;
    fs::create_directories(dir_);
    fs::permissions(dir_, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                              fs::perms::others_read | fs::perms::others_exec);
  }

  void TearDown() override {
    if (project_.empty() || file_.empty()) return;
    down();
    // Nothing of the run is left: no container, no network.
    EXPECT_EQ(leftovers("ps", "-a"), "") << "containers of " << project_ << " left";
    EXPECT_EQ(leftovers("network", "ls"), "") << "networks of " << project_ << " left";
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }

  // The compose file of `config` with the launcher's options.
  void emit(const std::string& config, std::vector<std::string> extra = {}) {
    file_ = (dir_ / "compose.yml").string();
    std::vector<std::string> argv{bin("continuum-launch"), config, "--emit-compose", file_};
    argv.insert(argv.end(), extra.begin(), extra.end());
    const RunResult r = run(argv, 60);
    ASSERT_EQ(r.status, 0) << r.err;
  }

  RunResult compose(std::vector<std::string> args, double timeout_s = 300) {
    std::vector<std::string> argv{kCompose, "--ansi", "never", "-p", project_, "-f", file_};
    argv.insert(argv.end(), args.begin(), args.end());
    return run(argv, timeout_s);
  }

  // `up --exit-code-from monitor`: the exit status is the monitor's verdict.
  RunResult up() {
    const auto t0 = std::chrono::steady_clock::now();
    RunResult r = compose({"up", "--exit-code-from", "monitor"});
    up_wall_s_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    return r;
  }

  void down() {
    const RunResult r = compose({"down", "--volumes", "--remove-orphans", "--timeout", "5"}, 120);
    EXPECT_EQ(r.status, 0) << r.out << r.err;
  }

  std::string leftovers(const std::string& what, const std::string& all) {
    const RunResult r = run(
        {docker_, what, all, "-q", "--filter", "label=com.docker.compose.project=" + project_}, 60);
    EXPECT_EQ(r.status, 0) << r.err;
    return r.out;
  }

  std::string container(const std::string& service) {
    const RunResult r = compose({"ps", "-q", service}, 60);
    std::string id = r.out;
    id.erase(std::remove(id.begin(), id.end(), '\n'), id.end());
    return id;
  }

  // The monitor's JSON summary, copied out of its (stopped) container.
  json monitor_summary() {
    const std::string out = (dir_ / "summary.json").string();
    const RunResult r = run({docker_, "cp", container("monitor") + ":/tmp/summary.json", out}, 60);
    if (r.status != 0) return nullptr;
    return json::parse(slurp(out), nullptr, false);
  }

  // The simulator's statistics: its last log line (--json), printed when it stopped.
  json sim_stats() {
    const RunResult r = compose({"logs", "--no-color", "sim"}, 60);
    for (const auto& l : lines_of(r.out)) {
      const auto bar = l.find("| {");
      if (bar == std::string::npos) continue;
      json j = json::parse(l.substr(bar + 2), nullptr, false);
      if (j.is_object() && j.contains("real_time_factor")) return j;
    }
    return nullptr;
  }

  std::string docker_, project_, file_;
  fs::path dir_;
  double up_wall_s_ = 0.0;
};

// The constraint rows of a monitor summary table ("containment held +0.299 ...").
std::vector<std::string> constraint_rows(const std::string& text) {
  std::vector<std::string> rows;
  const std::regex row(
      "(containment|collision|local_deviation|global_deviation) +(held|violated).*$");
  for (const auto& l : lines_of(text)) {
    std::smatch m;
    if (std::regex_search(l, m, row)) rows.push_back(m.str(0));
  }
  return rows;
}

}  // namespace

// The paper's team, the config baked into the image: held, exit 0, the summary
// in the compose output, and the flight bit-for-bit the host's (lockstep).
TEST_F(Docker, PaperTeamFliesInContainersAsOnTheHost) {
  emit(source("config/five_agent.yaml"));
  const RunResult r = up();
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("result: held (exit 0): every constraint held"), std::string::npos) << r.out;
  const auto rows = constraint_rows(r.out);
  ASSERT_EQ(rows.size(), 4u) << r.out;
  for (const auto& row : rows) EXPECT_NE(row.find(" held "), std::string::npos) << row;
  // Every process its own container, on the run's bridge network.
  const std::string ids = leftovers("ps", "-a");
  std::vector<std::string> argv{docker_, "inspect", "-f", "{{.HostConfig.NetworkMode}}"};
  for (const auto& id : lines_of(ids)) argv.push_back(id);
  const RunResult net = run(argv, 60);
  const auto modes = lines_of(net.out);
  EXPECT_EQ(modes.size(), 8u) << net.out << net.err;  // sim, 5 agents, mission, monitor
  for (const auto& m : modes) EXPECT_EQ(m, project_ + "_team");
  EXPECT_EQ(run({docker_, "network", "inspect", "-f", "{{.Driver}}", project_ + "_team"}, 60).out,
            "bridge\n");
  const json sim = sim_stats();
  ASSERT_TRUE(sim.is_object()) << compose({"logs", "sim"}).out;

  // The same flight on the host.
  const RunResult host = run(
      {bin("continuum-launch"), source("config/five_agent.yaml"), "--no-monitor-live", "--json"},
      300);
  ASSERT_EQ(host.status, 0) << host.err;
  EXPECT_EQ(constraint_rows(host.err), rows) << host.err;
  const json h = json::parse(host.out);
  std::printf(
      "containers: compose up %.1f s (wall), real-time factor %.2f; host: real-time factor "
      "%.2f\n",
      up_wall_s_, sim["real_time_factor"].get<double>(), h["real_time_factor"].get<double>());
  EXPECT_EQ(sim["sim_time_s"], h["sim"]["sim_time_s"]);
}

// The paper's team secured in containers: each service mounts its own
// identity only, and the flight holds as on the host. The image runs as uid
// 1000, so the PKI is made as that user (docs/security.md#deployment).
TEST_F(Docker, SecuredPaperTeamFliesInContainers) {
  const std::string pki = (dir_ / "pki").string();
  RunResult r = run({bin("continuum-pki"), source("config/five_agent.yaml"), "--out", pki}, 60);
  ASSERT_EQ(r.status, 0) << r.err;
  r = run({"/bin/chown", "-R", "1000:1000", pki}, 60);
  ASSERT_EQ(r.status, 0) << r.err;
  emit(source("config/five_agent.yaml"), {"--secure", "--pki", pki});
  r = up();
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("result: held (exit 0): every constraint held"), std::string::npos) << r.out;
  const auto rows = constraint_rows(r.out);
  ASSERT_EQ(rows.size(), 4u) << r.out;
  for (const auto& row : rows) EXPECT_NE(row.find(" held "), std::string::npos) << row;
  const json m = monitor_summary();
  ASSERT_TRUE(m.is_object());
  EXPECT_EQ(m["held"], true);
  for (const auto& [id, a] : m["agents"].items()) EXPECT_EQ(a["mission_complete"], true) << id;
  const json sim = sim_stats();
  ASSERT_TRUE(sim.is_object()) << compose({"logs", "sim"}).out;
  std::printf("secured containers: compose up %.1f s (wall), real-time factor %.2f\n", up_wall_s_,
              sim["real_time_factor"].get<double>());
}

// A user's own team: a 12-agent config made by continuum-team outside the
// image, mounted read-only from the host.
TEST_F(Docker, MountedTwelveAgentTeamFlies) {
  const std::string cfg = (dir_ / "team12.yaml").string();
  const RunResult gen = run({bin("continuum-team"), "generate", "--agents", "12", "-o", cfg});
  ASSERT_EQ(gen.status, 0) << gen.err;
  ::chmod(cfg.c_str(), 0644);
  // 15 containers on a shared 2-core host: a liveliness lease (wall clock)
  // four times the default, so that a loaded host's stall is not taken for a
  // dead process. Lockstep: the flight itself does not change. The setpoint
  // interface (the autopilots in the simulator's container) flies it in a
  // fraction of the motors interface's wall time.
  emit(cfg, {"--set", "faults.liveliness_lease=2.0", "--set", "vehicle.interface=setpoint"});
  EXPECT_NE(slurp(file_).find(cfg + ":/opt/continuum/team/team12.yaml:ro"), std::string::npos);
  const RunResult r = up();
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("result: held (exit 0)"), std::string::npos) << r.out;
  const json mon = monitor_summary();
  ASSERT_TRUE(mon.is_object());
  EXPECT_EQ(mon["agents"].size(), 12u) << mon.dump(2);
  std::printf("12 agents in 15 containers: compose up %.1f s (wall)\n", up_wall_s_);
}

// The discovery server as a service of its own; no multicast needed.
TEST_F(Docker, DiscoveryServerAsAService) {
  emit(source("config/five_agent.yaml"), {"--discovery-server"});
  const RunResult r = up();
  ASSERT_EQ(r.status, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("result: held (exit 0)"), std::string::npos) << r.out;
  EXPECT_NE(compose({"logs", "--no-color", "discovery"}).out.find("Server is running"),
            std::string::npos);
}

// Real time: one follower's container killed mid-flight. As for a dead agent
// on one machine (docs/reliability.md): its ESCs stop its motors at
// vehicle.command_timeout and it falls, the others fly on and land, the
// monitor names the lost agent; no two vehicles touch.
TEST_F(Docker, RealTimeFollowerContainerKilledMidFlight) {
  // The tests' 15 or so containers share two cores with whatever else runs:
  // wall-clock limits a few times the defaults, so that only the kill (not a
  // loaded host) loses an agent. The rules acting are the same.
  emit(source("config/five_agent.yaml"),
       {"--realtime", "--set", "team.follower_mode=local", "--set", "faults.deadline_periods=60",
        "--set", "faults.liveliness_lease=1.5", "--set", "control.neighbor_timeout=1.0"});
  // Detached: `up --exit-code-from` would end the run when the killed one exits.
  const RunResult u = compose({"up", "--detach"});
  ASSERT_EQ(u.status, 0) << u.out << u.err;
  const std::string monitor = container("monitor");
  ASSERT_FALSE(monitor.empty());
  // Mid-plan: the plan starts at 7.1 s (sim time), about as long after the
  // MissionCommand in real time.
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (compose({"logs", "--no-color", "mission"}, 30).out.find("MissionCommand sent") ==
         std::string::npos) {
    ASSERT_LT(std::chrono::steady_clock::now(), give_up) << compose({"logs"}).out;
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  std::this_thread::sleep_for(std::chrono::seconds(10));
  const RunResult k = run({docker_, "kill", container("agent5")}, 60);
  ASSERT_EQ(k.status, 0) << k.err;
  const RunResult w = run({docker_, "wait", monitor}, 240);
  ASSERT_EQ(w.status, 0) << w.err;
  const std::string verdict = lines_of(w.out).empty() ? "" : lines_of(w.out).front();
  const std::string logs = compose({"logs", "--no-color"}).out;
  EXPECT_NE(verdict, "0") << "the flight with a lost agent cannot count as held\n" << logs;
  EXPECT_NE(logs.find("continuum-sim: agent 5 lost"), std::string::npos) << logs;
  // Its ESCs stopped the motors before the 1.5 s lease ran out: the vehicle fell
  // where it was instead of flying on its last command into a teammate.
  EXPECT_NE(logs.find("continuum-sim: agent 5: no motor command for"), std::string::npos) << logs;
  const json mon = monitor_summary();
  ASSERT_TRUE(mon.is_object()) << logs;
  EXPECT_TRUE(mon["lost_agents"].contains("5")) << mon.dump(2);
  EXPECT_EQ(mon["lost_agents"].size(), 1u) << mon.dump(2);
  EXPECT_EQ(mon["flight_ended"], true) << mon.dump(2);
  // Nothing collides: the collision constraint held between the flying vehicles.
  EXPECT_EQ(mon["constraints"]["collision"]["held"], true) << mon.dump(2);
  std::printf("monitor: exit %s, %s\n", verdict.c_str(), mon["reason"].dump().c_str());
}

// Bad input: a config the image cannot read fails clearly, non-zero, and
// leaves nothing running.
TEST_F(Docker, ConfigTheImageCannotReadFailsClearly) {
  const std::string cfg = (dir_ / "private.yaml").string();
  fs::copy_file(source("config/five_agent.yaml"), cfg);
  emit(cfg);
  ::chmod(cfg.c_str(), 0600);  // the image's user (uid 1000) may not read it
  const RunResult r = up();
  EXPECT_NE(r.status, 0) << r.out << r.err;
  const std::string logs = compose({"logs", "--no-color"}).out;
  // Every process says why (docker-compose 1.29's `up` itself only reports the
  // agents unhealthy, after their healthchecks' retries).
  EXPECT_NE(logs.find("/opt/continuum/team/private.yaml: cannot open file"), std::string::npos)
      << r.out << r.err << logs;
  // Nothing running once `up` has returned, before any `down`.
  EXPECT_EQ(leftovers("ps", "--all=false"), "") << "still running";
}

// Bad input: a config of a newer schema than the image reads.
TEST_F(Docker, ConfigNewerThanTheImageFailsClearly) {
  const std::string cfg = (dir_ / "future.yaml").string();
  fs::copy_file(source("config/five_agent.yaml"), cfg);
  emit(cfg);
  // Written by a newer Continuum after the compose file was made.
  const std::string body = slurp(cfg);
  std::ofstream(cfg) << "schema: 2\n" << body;
  ::chmod(cfg.c_str(), 0644);
  const RunResult r = up();
  EXPECT_NE(r.status, 0) << r.out << r.err;
  const std::string logs = compose({"logs", "--no-color"}).out;
  EXPECT_NE((r.out + r.err + logs).find("config schema 2 is newer than this build"),
            std::string::npos)
      << r.out << r.err << logs;
  // Nothing running once `up` has returned, before any `down`.
  EXPECT_EQ(leftovers("ps", "--all=false"), "") << "still running";
}
