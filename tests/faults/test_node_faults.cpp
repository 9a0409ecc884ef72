// Real continuum-agent and continuum-monitor processes fed over DDS by the
// test: configuration fingerprints that differ (the mission is refused, the
// message names the file and both fingerprints) and hostile teammate states
// and sensor samples (rejected, counted per reason in the agent's stats).
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "agent_harness.hpp"

using namespace std::chrono_literals;
namespace ft = continuum::faults_test;
namespace cdds = continuum::dds;
namespace msg = continuum::msg;

namespace {

using MissionWriter = cdds::Writer<msg::MissionCommand, msg::MissionCommandPubSubType>;
using StateWriter = cdds::Writer<msg::AgentState, msg::AgentStatePubSubType>;
using FrameWriter = cdds::Writer<msg::SensorFrame, msg::SensorFramePubSubType>;

// The DEADLINEs the agents' and the simulator's writers offer (the default
// faults.deadline_periods of the default rates): a reader requesting one
// matches no writer that offers none.
const cdds::Watch kStateStream{continuum::deadline_s(continuum::FaultParams{}, 60.0), {}};
const cdds::Watch kFrameStream{continuum::deadline_s(continuum::FaultParams{}, 400.0), {}};

msg::MissionCommand mission(std::uint64_t fingerprint) {
  msg::MissionCommand m;
  m.seq(1);
  m.takeoff_time_s(0.5);
  m.mission_start_time_s(7.125);
  m.config_fingerprint(fingerprint);
  return m;
}

msg::AgentState state(int id, std::uint64_t tick, double t, std::uint64_t fingerprint) {
  msg::AgentState s;
  s.id(id);
  s.tick(tick);
  s.stamp_s(t);
  s.mode(2);
  s.position_m(ft::v3(0.0, 1.0, 1.5));
  s.desired_position_m(ft::v3(0.0, 1.0, 1.5));
  s.global_desired_m(ft::v3(0.0, 1.0, 1.5));
  s.config_fingerprint(fingerprint);
  return s;
}

msg::SensorFrame frame(std::uint64_t tick) {
  msg::SensorFrame f;
  f.tick(tick);
  f.time_s(static_cast<double>(tick) / 400.0);
  f.imu_stamp_s(f.time_s());
  f.accel_m_s2(ft::v3(0.0, 0.0, 9.81));
  f.attitude_stamp_s(f.time_s());
  msg::Quat q;
  q.w(1.0);
  f.attitude(q);
  return f;
}

// Two configs that differ in one value: the agent and the monitor given B
// refuse a mission sent for A, and say which file and which fingerprints.
TEST(ConfigFingerprint, AgentAndMonitorRefuseAMissionForAnotherConfig) {
  ft::DdsFixture fx;
  const std::string a = fx.config("a.yaml", {});
  const std::string b = fx.config("b.yaml", {"team.delta=0.41"});
  const auto fa = continuum::load_team_config(a).fingerprint;
  const auto fb = continuum::load_team_config(b).fingerprint;
  ASSERT_NE(fa, fb);
  MissionWriter w(fx.participant(), cdds::topics::mission(), cdds::Qos::kLatched);
  w.write(mission(fa));
  const std::string d = std::to_string(fx.domain());
  ft::Proc agent({fx.bin("continuum-agent"), "--id", "1", "--config", b, "--domain", d},
                 fx.path("agent.err"));
  ft::Proc monitor(
      {fx.bin("continuum-monitor"), "--config", b, "--domain", d, "--no-live", "--no-truth"},
      fx.path("monitor.err"));
  EXPECT_EQ(agent.wait(20.0), 2) << agent.err();
  EXPECT_NE(agent.err().find(b), std::string::npos) << agent.err();
  EXPECT_NE(agent.err().find(ft::hex(fa)), std::string::npos) << agent.err();
  EXPECT_NE(agent.err().find(ft::hex(fb)), std::string::npos) << agent.err();
  EXPECT_NE(agent.err().find("refusing the mission"), std::string::npos) << agent.err();
  EXPECT_EQ(monitor.wait(20.0), 2) << monitor.err();
  EXPECT_NE(monitor.err().find(ft::hex(fa)), std::string::npos) << monitor.err();
}

// A teammate flying another configuration: follower 4 (local mode) hears
// in-neighbour 1 carry A's fingerprint while it loaded B.
TEST(ConfigFingerprint, AFollowerRefusesATeammateWithAnotherConfig) {
  ft::DdsFixture fx;
  const std::string a = fx.config("a.yaml", {"team.follower_mode=local"});
  const std::string b =
      fx.config("b.yaml", {"team.follower_mode=local", "control.land_speed=0.31"});
  const auto fa = continuum::load_team_config(a).fingerprint;
  StateWriter s1(fx.participant(), cdds::topics::state(1), cdds::Qos::kLossless, kStateStream);
  const std::string d = std::to_string(fx.domain());
  ft::Proc agent({fx.bin("continuum-agent"), "--id", "4", "--config", b, "--domain", d},
                 fx.path("agent.err"));
  ASSERT_TRUE(ft::wait_matched(s1)) << agent.err();
  // Again and again: a volatile reader can miss a sample written just after
  // matching (docs/topics.md).
  int status = -1;
  for (int i = 0; i < 400 && status < 0; ++i) {
    s1.write(state(1, 0, 0.0, fa));
    status = agent.wait(0.05);
  }
  EXPECT_EQ(status, 2) << agent.err();
  EXPECT_NE(agent.err().find("agent 1 carries fingerprint " + ft::hex(fa)), std::string::npos)
      << agent.err();
  EXPECT_NE(agent.err().find(b), std::string::npos) << agent.err();
}

// Hostile in-neighbour states and broken sensor samples: each class is
// rejected, counted per reason, and the agent keeps running.
TEST(SampleValidation, AgentRejectsAndCountsEveryClass) {
  ft::DdsFixture fx;
  const std::string cfg = fx.config("local.yaml", {"team.follower_mode=local"});
  const auto fp = continuum::load_team_config(cfg).fingerprint;
  MissionWriter mw(fx.participant(), cdds::topics::mission(), cdds::Qos::kLatched);
  mw.write(mission(fp));
  StateWriter s1(fx.participant(), cdds::topics::state(1), cdds::Qos::kLossless, kStateStream);
  FrameWriter fw(fx.participant(), cdds::topics::sensors(4), cdds::Qos::kStream, kFrameStream);
  const std::string stats = fx.path("agent4.json");
  // Real time: the agent does not wait for in-neighbours the test never sends.
  ft::Proc agent({fx.bin("continuum-agent"), "--id", "4", "--config", cfg, "--domain",
                  std::to_string(fx.domain()), "--realtime", "--stats-file", stats},
                 fx.path("agent.err"));
  std::atomic<std::uint32_t> reported{0};
  cdds::Reader<msg::AgentState, msg::AgentStatePubSubType> s4(
      fx.participant(), cdds::topics::state(4), cdds::Qos::kLossless,
      [&](const msg::AgentState& s) { reported.store(s.rejected_samples()); }, kStateStream);
  ASSERT_TRUE(ft::wait_matched(s1)) << agent.err();
  ASSERT_TRUE(ft::wait_matched(fw)) << agent.err();
  // Our writers see the agent's readers before those see our writers; a
  // volatile reader misses what is written in between. Let discovery settle.
  std::this_thread::sleep_for(500ms);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  constexpr int kRounds = 20;
  // Simulated time starts at 100 s so "far in the past" (> 5 s) is possible.
  const std::uint64_t k0 = 40000;
  for (int i = 0; i < kRounds; ++i) {
    const std::uint64_t k = k0 + 7 * static_cast<std::uint64_t>(i);
    const double t = static_cast<double>(k) / 400.0;
    s1.write(state(1, k, t, fp));  // the good one
    s1.write(state(2, k, t, fp));  // agent 2 on agent 1's topic
    s1.write(state(99, k, t, fp));
    auto bad = state(1, k, t, fp);
    bad.position_m().y(nan);
    s1.write(bad);
    bad = state(1, k, t, fp);
    bad.velocity_m_s().x(1e6);
    s1.write(bad);
    s1.write(state(1, k, t + 100.0, fp));
    s1.write(state(1, k, t - 50.0, fp));
    std::this_thread::sleep_for(10ms);
    for (std::uint64_t j = 0; j < 7; ++j) {
      msg::SensorFrame f = frame(k + j);
      if (j == 3) {  // one fix with a NaN, one from the future, one fine
        f.mocap_count(2);
        f.mocap()[0].stamp_s(f.time_s() - 0.04);
        f.mocap()[0].attitude().w(1.0);
        f.mocap()[0].position_m().x(nan);
        f.mocap()[1].stamp_s(f.time_s() + 30.0);
        f.mocap()[1].attitude().w(1.0);
      }
      if (j == 5) f.gyro_rad_s().z(std::numeric_limits<double>::infinity());
      fw.write(f);
      std::this_thread::sleep_for(2ms);  // at most a few frames in flight (history 8)
    }
  }
  // Until the agent says it has rejected all of them (its AgentState carries
  // the count), more frames hand the last states to the stack.
  const std::uint32_t expected = 6 * kRounds + 3 * kRounds;
  std::uint64_t k = k0 + 7 * kRounds;
  const auto give_up = std::chrono::steady_clock::now() + 20s;
  while (reported.load() < expected && std::chrono::steady_clock::now() < give_up) {
    fw.write(frame(k++));
    std::this_thread::sleep_for(5ms);
  }
  EXPECT_EQ(reported.load(), expected) << agent.err();
  agent.signal(SIGTERM);
  ASSERT_EQ(agent.wait(20.0), 0) << agent.err();
  const auto j = nlohmann::json::parse(ft::slurp(stats));
  const auto& ns = j["rejected"]["neighbor_state"];
  EXPECT_EQ(ns["wrong_id"], kRounds) << j.dump(2);
  EXPECT_EQ(ns["unknown_id"], kRounds) << j.dump(2);
  EXPECT_EQ(ns["not_finite"], kRounds) << j.dump(2);
  EXPECT_EQ(ns["out_of_range"], kRounds) << j.dump(2);
  EXPECT_EQ(ns["future"], kRounds) << j.dump(2);
  EXPECT_EQ(ns["too_old"], kRounds) << j.dump(2);
  const auto& se = j["rejected"]["sensors"];
  // A NaN mocap fix and an infinite gyro: both not finite.
  EXPECT_EQ(se["not_finite"], 2 * kRounds) << j.dump(2);
  EXPECT_EQ(se["future"], kRounds) << j.dump(2);
  EXPECT_TRUE(j["config_mismatch"].is_null());
  // Real time: the deadlines it watched are in its stats (per teammate read).
  EXPECT_TRUE(j["deadlines_missed"]["sensors"].is_number()) << j.dump(2);
  EXPECT_TRUE(j["deadlines_missed"]["states"].is_object()) << j.dump(2);
  EXPECT_NE(agent.err().find("wrong_id"), std::string::npos) << agent.err();
}

}  // namespace
