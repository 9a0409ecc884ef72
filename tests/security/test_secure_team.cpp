// DDS Security end to end: the secured team flies as the unsecured one does,
// intruders get nothing in and nothing out, an identity writes only its own
// topics, a monitor that rejoins is authenticated again, and every bad input
// is refused before anything starts.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <signal.h>

#include <fastdds/rtps/transport/test_UDPv4TransportDescriptor.h>
#include <fastrtps/utils/IPLocator.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <atomic>
#include <fstream>
#include <functional>
#include <iostream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <thread>

#include "../e2e/run.hpp"
#include "../faults/live_run.hpp"
#include "continuum/dds/alive.hpp"
#include "continuum/dds/dds.hpp"
#include "continuum/dds/profile.hpp"
#include "continuum/dds/security.hpp"
#include "continuum/dds/topics.hpp"
#include "continuumPubSubTypes.h"
#include "fixture.hpp"

namespace fs = std::filesystem;
namespace cdds = continuum::dds;
namespace msg = continuum::msg;
namespace topics = continuum::dds::topics;
using continuum::faults_test::LiveRun;
using continuum::security_test::bin;
using continuum::security_test::src;
using continuum::security_test::TeamPki;
using continuum::test::run;
using nlohmann::json;
using ::testing::HasSubstr;

namespace {

using StateWriter = cdds::Writer<msg::AgentState, msg::AgentStatePubSubType>;
using CommandWriter = cdds::Writer<msg::MotorCommand, msg::MotorCommandPubSubType>;
using MissionWriter = cdds::Writer<msg::MissionCommand, msg::MissionCommandPubSubType>;

/// The flight's own figures (the paper-config baseline's): verdict, sigma_min,
/// end time, each constraint's margin and each agent's deviations.
json figures(const json& j) {
  const json& m = j["monitor"];
  json out = {{"held", m["held"]},
              {"min_singular_value", m["min_singular_value"]},
              {"sim_time_s", j["sim_time_s"]}};
  for (const auto& [name, c] : m["constraints"].items())
    out["constraint." + name] = {c["held"], c["worst_margin_m"]};
  for (const auto& [id, a] : j["agents"].items())
    for (const char* k : {"local_deviation", "global_deviation"})
      out["agent." + id + "." + k] = a[k];
  return out;
}

/// The DDS domain the launcher picked, from its children's --domain.
int launched_domain(const LiveRun& r, double timeout_s = 20.0) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < end) {
    for (const auto& [pid, args] : r.children())
      for (std::size_t i = 0; i + 1 < args.size(); ++i)
        if (args[i] == "--domain") return std::stoi(args[i + 1]);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return -1;
}

/// What an intruder writes is marked, so that what it reads of its own (its
/// readers match its own writers) is not counted as the team's.
constexpr std::uint64_t kForgedTick = std::uint64_t(1) << 60;
bool forged(const msg::AgentState& s) { return s.stamp_s() < 0.0; }
bool forged(const msg::MotorCommand& c) { return c.tick() >= kForgedTick; }
bool forged(const msg::MissionCommand& m) { return m.seq() == 99; }
template <class T>
bool forged(const T&) {
  return false;
}

/// A participant on the team's domain that reads every topic of the team and
/// writes forged states and commands (and the mission) as long as it lives.
class Intruder {
 public:
  Intruder(int domain, const std::string& name, const std::string& security,
           const continuum::TeamConfig& cfg, bool forge_mission)
      : p_(domain, name, security) {
    for (const auto& a : cfg.agents) {
      read<msg::AgentState, msg::AgentStatePubSubType>(topics::state(a.id), cdds::Qos::kLossless);
      read<msg::SensorFrame, msg::SensorFramePubSubType>(topics::sensors(a.id), cdds::Qos::kStream);
      read<msg::MotorCommand, msg::MotorCommandPubSubType>(topics::command(a.id),
                                                           cdds::Qos::kStream);
    }
    read<msg::GroundTruth, msg::GroundTruthPubSubType>(topics::ground_truth(),
                                                       cdds::Qos::kLossless);
    read<msg::MissionCommand, msg::MissionCommandPubSubType>(topics::mission(),
                                                             cdds::Qos::kLatched);
    // Leader 1 is an in-neighbour of the followers; 1's commands drive vehicle 1.
    state_ = std::make_unique<StateWriter>(p_, topics::state(1), cdds::Qos::kLossless);
    command_ = std::make_unique<CommandWriter>(p_, topics::command(1), cdds::Qos::kStream);
    if (forge_mission)
      mission_ = std::make_unique<MissionWriter>(p_, topics::mission(), cdds::Qos::kLatched);
    forger_ = std::jthread([this](std::stop_token stop) {
      msg::AgentState s;
      s.id(1);
      s.stamp_s(-1.0);
      s.position_m().z(9.0);
      msg::MotorCommand c;
      c.throttle({1.0, 1.0, 1.0, 1.0});
      msg::MissionCommand m;
      m.seq(99);
      m.land_now(true);
      for (std::uint64_t k = 0; !stop.stop_requested(); ++k) {
        s.tick(k);
        c.tick(kForgedTick + k);
        state_->write(s);
        command_->write(c);
        if (mission_ && k % 50 == 0) mission_->write(m);
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
      }
    });
  }
  ~Intruder() { forger_ = {}; }
  std::uint64_t received() const { return received_.load(); }
  /// Readers that matched its forging writers, less its own reader of each topic.
  int forgers_matched() const {
    const int own = mission_ ? 3 : 2;
    return state_->matched() + command_->matched() + (mission_ ? mission_->matched() : 0) - own;
  }

 private:
  template <class T, class PubSubType>
  void read(const std::string& topic, cdds::Qos qos) {
    auto r = std::make_shared<cdds::Reader<T, PubSubType>>(p_, topic, qos, [this](const T& sample) {
      if (!forged(sample)) received_.fetch_add(1);
    });
    readers_.push_back(r);
  }

  cdds::Participant p_;
  std::atomic<std::uint64_t> received_{0};
  std::vector<std::shared_ptr<void>> readers_;
  std::unique_ptr<StateWriter> state_;
  std::unique_ptr<CommandWriter> command_;
  std::unique_ptr<MissionWriter> mission_;
  std::jthread forger_;
};

/// A participant of the team (a valid identity) whose unicast messages never
/// leave: its SPDP announcements (multicast on loopback) are heard, its
/// handshake messages are not, so every peer's handshake with it stays
/// pending for as long as it lives: the stall Fast DDS 2.9.1 leaves some pairs
/// in (docs/security.md), made to order.
class MutePeer {
 public:
  MutePeer(int domain, const std::string& name, const std::string& identity_dir) {
    namespace f = eprosima::fastdds::dds;
    auto* factory = f::DomainParticipantFactory::get_instance();
    f::DomainParticipantQos qos;
    factory->get_default_participant_qos(qos);
    qos.name(name);
    auto udp = std::make_shared<eprosima::fastdds::rtps::test_UDPv4TransportDescriptor>();
    udp->interfaceWhiteList.push_back("127.0.0.1");
    udp->locator_filter_ = [](const eprosima::fastdds::rtps::Locator& to) {
      return !eprosima::fastrtps::rtps::IPLocator::isMulticast(to);  // true: dropped
    };
    qos.transport().use_builtin_transports = false;
    qos.transport().user_transports = {udp};
    cdds::add_security(qos, cdds::identity_files(identity_dir));
    p_ = factory->create_participant(domain, qos);
    if (!p_) throw std::runtime_error("cannot create the mute peer");
  }
  ~MutePeer() {
    eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->delete_participant(p_);
  }
  MutePeer(const MutePeer&) = delete;
  MutePeer& operator=(const MutePeer&) = delete;

 private:
  eprosima::fastdds::dds::DomainParticipant* p_ = nullptr;
};

std::vector<std::string> launch_args(const std::string& config) {
  return {bin("continuum-launch"), src(config), "--json", "--no-monitor-live"};
}

// A lockstep flight of `config` (with `sets`) unsecured, then secured with two
// intruders forging leader 1's state and vehicle 1's motor commands all along
// (and the mission, the unsecured one): the figures must be the same, and no
// intruder endpoint ever matched or received anything. Returns the secured run's JSON.
json fly_with_intruders(const std::string& config, const std::vector<std::string>& sets) {
  auto args = launch_args(config);
  for (const auto& s : sets) args.insert(args.end(), {"--set", s});
  const auto plain = run(args, 300);
  EXPECT_TRUE(plain.status == 0 || plain.status == 1) << plain.err;

  TeamPki team(config, sets), others(config, sets);
  // The other team's "agent1" grants itself every topic: its own CA signs what it likes.
  const std::string forged = others.file("agent1", cdds::kPermissionsFile);
  fs::remove(forged);
  continuum::pki::sign_document(
      continuum::pki::permissions_xml({"agent1", {"*"}, {"*"}}, "CN=agent1,O=Continuum",
                                      others.cfg.security, others.made.not_before,
                                      others.made.not_after),
      others.made.permissions_ca, continuum::pki::ca_key_file(others.made.permissions_ca), forged);
  args.insert(args.end(), {"--secure", "--pki", team.made.dir});
  LiveRun secured(args);
  const int domain = launched_domain(secured);
  EXPECT_GE(domain, 0) << secured.err();
  if (domain < 0) return json::object();
  std::optional<Intruder> other_ca, unsecured;
  other_ca.emplace(domain, "intruder-other-ca", others.identity("agent1"), team.cfg, false);
  unsecured.emplace(domain, "intruder-unsecured", "", team.cfg, true);
  EXPECT_EQ(secured.finish(300), plain.status) << secured.err();
  EXPECT_EQ(other_ca->received(), 0u);
  EXPECT_EQ(unsecured->received(), 0u);
  EXPECT_EQ(other_ca->forgers_matched(), 0);
  EXPECT_EQ(unsecured->forgers_matched(), 0);
  const json a = json::parse(plain.out), b = json::parse(secured.out());
  EXPECT_EQ(figures(b), figures(a));
  return b;
}

// The paper's five-agent flight, secured: every constraint held, and the very
// flight of the unsecured run although vehicle 1's commands were forged throughout.
TEST(SecureTeam, PaperFlightHoldsAndEqualsUnsecuredWhileIntrudersGetNothing) {
  const json j = fly_with_intruders("config/five_agent.yaml", {});
  EXPECT_TRUE(j["monitor"]["held"].get<bool>());
}

// Local mode: the followers fly on their in-neighbours' states, leader 1's
// among them, forged all along; they keep flying on the real ones.
TEST(SecureTeam, FollowersFlyOnTheirRealInNeighboursWhileIntrudersForgeOne) {
  fly_with_intruders("config/five_agent_local_wind.yaml", {});
}

// Agent 2's identity: its own topics yes; agent 1's, and the mission, no.
TEST(SecureTeam, AnIdentityWritesOnlyItsOwnTopics) {
  TeamPki team;
  auto lock = continuum::launch::DomainLock::acquire_any(static_cast<std::uint64_t>(::getpid()));
  ASSERT_TRUE(lock);
  cdds::Participant p(lock->id(), "agent2-identity", team.identity("agent2"));
  EXPECT_NO_THROW(StateWriter(p, topics::state(2), cdds::Qos::kLossless));
  EXPECT_NO_THROW(CommandWriter(p, topics::command(2), cdds::Qos::kStream));
  EXPECT_THROW(StateWriter(p, topics::state(1), cdds::Qos::kLossless), cdds::DdsError);
  EXPECT_THROW(CommandWriter(p, topics::command(1), cdds::Qos::kStream), cdds::DdsError);
  EXPECT_THROW(MissionWriter(p, topics::mission(), cdds::Qos::kLatched), cdds::DdsError);
  // Nor read another vehicle's sensors.
  EXPECT_THROW((cdds::Reader<msg::SensorFrame, msg::SensorFramePubSubType>(
                   p, topics::sensors(1), cdds::Qos::kStream, [](const msg::SensorFrame&) {})),
               cdds::DdsError);
}

// What a secured participant takes for a stalled handshake: a peer it heard
// and never authenticated (the mute one), never one it authenticated nor one
// without security. A peer of another CA is usually refused, but Fast DDS
// 2.9.1 can leave that handshake pending on one side too (1 run in ~10 here):
// it is not asserted on, and such a peer can cost a waiting process a
// renewal (docs/security.md).
TEST(SecureTeam, AStalledHandshakeIsTheOnlyOneReported) {
  TeamPki team;
  TeamPki others;  // another CA
  ASSERT_EQ(cdds::use_profile_file(src("config/dds_localhost.xml")), "");
  auto lock = continuum::launch::DomainLock::acquire_any(static_cast<std::uint64_t>(::getpid()));
  ASSERT_TRUE(lock);
  const int d = lock->id();
  cdds::Participant observer(d, "observer", team.identity("monitor"));
  cdds::Participant good(d, "good", team.identity("sim"));
  cdds::Participant foreign(d, "foreign", others.identity("sim"));
  cdds::Participant unsecured(d, "unsecured");
  MutePeer mute(d, "mute", team.identity("agent1"));
  EXPECT_TRUE(cdds::Participant(d, "plain").stalled_handshakes(0.0).empty());  // not secured
  auto names = [](const std::vector<continuum::Handshakes::Stalled>& v) {
    std::set<std::string> out;
    for (const auto& s : v) out.insert(s.name);
    return out;
  };
  // Normal handshakes take about a second here; a stalled one never ends.
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (!names(observer.stalled_handshakes(3.0)).count("mute") &&
         std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::this_thread::sleep_for(std::chrono::seconds(1));  // whatever else would stall by now
  // Every secured peer that heard it sees it stalled, and nothing of its own team.
  for (const auto* p : {&observer, &good}) {
    const auto stalled = p->stalled_handshakes(3.0);
    const auto n = names(stalled);
    EXPECT_TRUE(n.count("mute")) << continuum::describe(stalled);
    for (const char* other : {"observer", "good", "unsecured", "plain"})
      EXPECT_FALSE(n.count(other)) << other << ": " << continuum::describe(stalled);
    for (const auto& s : stalled) {
      if (s.name == "mute") {
        EXPECT_GT(s.pending_s, 3.0);
      }
    }
  }
}

// A monitor waiting for its team while a handshake stalls renews its
// participant, once the handshake has been pending security.renew_after, and
// the renewed monitor is served: it judges the whole flight. The old
// participant's teardown is bounded (kTeardownLimit_s): Fast DDS 2.9.1 can
// deadlock there (eProsima/Fast-DDS#6502), which once left a renewed monitor
// silent after its renewal line.
TEST(SecureTeam, AMonitorWaitingBesideAStalledHandshakeRenewsAndIsServed) {
  TeamPki team;
  ASSERT_EQ(cdds::use_profile_file(src("config/dds_localhost.xml")), "");
  auto lock = continuum::launch::DomainLock::acquire_any(static_cast<std::uint64_t>(::getpid()));
  ASSERT_TRUE(lock);
  const std::string d = std::to_string(lock->id());
  auto mute = std::make_unique<MutePeer>(lock->id(), "mute", team.identity("agent1"));
  LiveRun mon({bin("continuum-monitor"), "--config", src("config/five_agent.yaml"), "--domain", d,
               "--security", team.identity("monitor"), "--dds-profile",
               src("config/dds_localhost.xml"), "--no-live", "--json", "--timeout", "200", "--set",
               "security.renew_after=2"});
  ASSERT_TRUE(mon.wait_line("renewing this monitor's participant (renewal 1 of 3", 30))
      << mon.err();
  EXPECT_THAT(mon.err(), HasSubstr("the DDS Security handshake with mute (pending 2."));
  // Gone; a renewed participant that heard it first may renew once more.
  mute.reset();
  // The team on that domain; the test holds its lock, the launcher takes one
  // in a directory of its own.
  continuum::launch::TempDir locks("continuum-locks");
  ::setenv("CONTINUUM_DOMAIN_LOCK_DIR", locks.path().c_str(), 1);
  auto args = launch_args("config/five_agent.yaml");
  // The same config as the monitor's: the fingerprint covers every key.
  args.insert(args.end(), {"--secure", "--pki", team.made.dir, "--domain", d, "--set",
                           "security.renew_after=2"});
  const auto r = run(args, 300);
  ::unsetenv("CONTINUUM_DOMAIN_LOCK_DIR");
  EXPECT_EQ(r.status, 0) << r.err;
  EXPECT_EQ(mon.finish(60), 0) << mon.err();
  const json j = json::parse(mon.out());
  EXPECT_TRUE(j["held"].get<bool>()) << j.dump(2);
  for (const auto& [id, a] : j["agents"].items())
    EXPECT_FALSE(a["last_mode"].is_null()) << "no state of agent " << id;
}

// The same rule onboard: an agent waiting for its in-neighbours and the
// simulator while a handshake stalls renews its participant, and the renewed
// one is authenticated (a teammate's watch of its token matches it).
TEST(SecureTeam, AnAgentWaitingBesideAStalledHandshakeRenewsItsParticipant) {
  TeamPki team;
  ASSERT_EQ(cdds::use_profile_file(src("config/dds_localhost.xml")), "");
  auto lock = continuum::launch::DomainLock::acquire_any(static_cast<std::uint64_t>(::getpid()));
  ASSERT_TRUE(lock);
  const int d = lock->id();
  auto mute = std::make_unique<MutePeer>(d, "mute", team.identity("sim"));
  LiveRun agent({bin("continuum-agent"), "--id", "4", "--config", src("config/five_agent.yaml"),
                 "--domain", std::to_string(d), "--security", team.identity("agent4"),
                 "--dds-profile", src("config/dds_localhost.xml"), "--set",
                 "security.renew_after=2"});
  ASSERT_TRUE(agent.wait_line("renewing this agent's participant (renewal 1 of 3", 30))
      << agent.err();
  EXPECT_THAT(agent.err(), HasSubstr("the DDS Security handshake with mute (pending 2."));
  mute.reset();
  cdds::Participant sim(d, "sim", team.identity("sim"));
  cdds::AliveWatch watch(sim, topics::alive(4), 0.5, [](bool) {});
  const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  while (watch.matched() < 1 && std::chrono::steady_clock::now() < end)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  EXPECT_EQ(watch.matched(), 1) << agent.err();
  ::kill(agent.pid(), SIGINT);
  EXPECT_EQ(agent.finish(30), 0) << agent.err();
}

// A monitor that joins a secured real-time flight, several times over, is
// authenticated each time and receives every agent's states; one that meets
// the pair Fast DDS 2.9.1 never authenticates (docs/security.md) renews its
// participant after security.renew_after (5 s) and is served within the
// join's 20 s. Each join's summary is written before its participant's
// bounded teardown: a teardown deadlocked in Fast DDS (eProsima/Fast-DDS#6502)
// costs it kTeardownLimit_s, never its summary or its exit.
TEST(SecureTeam, MonitorRejoiningARealTimeFlightIsServedEachTime) {
  TeamPki team;
  auto args = launch_args("config/five_agent.yaml");
  // This test is about authentication: a loaded machine must not land the
  // team early (a late state, a lost leader, a token late by half a second),
  // and the plan (72 s) outlasts the three joins.
  const std::vector<std::string> sets{"faults.deadline_periods=60", "control.neighbor_timeout=2",
                                      "faults.liveliness_lease=2", "plan.segment_duration=12"};
  args.insert(args.end(), {"--realtime", "--secure", "--pki", team.made.dir});
  for (const auto& s : sets) args.insert(args.end(), {"--set", s});
  LiveRun flight(args);
  ASSERT_TRUE(flight.wait_line("continuum-launch: domain ", 60)) << flight.err();
  const int domain = launched_domain(flight);
  for (int k = 0; k < 3; ++k) {
    std::vector<std::string> mon{bin("continuum-monitor"), "--config",
                                 src("config/five_agent.yaml"), "--domain", std::to_string(domain),
                                 "--security", team.identity("monitor"),
                                 // The launched team's transports: UDP on loopback only.
                                 "--dds-profile", src("config/dds_localhost.xml"), "--no-live",
                                 "--json", "--no-truth", "--timeout", "20"};
    for (const auto& s : sets) mon.insert(mon.end(), {"--set", s});
    // 20 s per join: on a loaded machine a lost handshake message costs
    // seconds (resent after 0.5 s, then 1, 2, 4 s; docs/security.md), and a
    // renewal 5 s more. The summary comes by 20 s + kTeardownLimit_s.
    const auto r = run(mon, 60);
    ASSERT_FALSE(r.out.empty()) << "rejoin " << k << ": " << r.err;
    if (r.err.find("renewing this monitor's participant") != std::string::npos)
      std::cout << "rejoin " << k << " renewed its participant: " << r.err;
    // Stdout is the summary alone (Fast DDS's own log goes to stderr).
    const json j = json::parse(r.out, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << "rejoin " << k << ": stdout is not one JSON object:\n"
                                   << r.out << "\nstderr:\n"
                                   << r.err;
    EXPECT_GT(j["samples_seen"].get<long>(), 0) << "rejoin " << k << ": " << r.err;
    for (const auto& [id, a] : j["agents"].items())
      EXPECT_FALSE(a["last_mode"].is_null())
          << "rejoin " << k << ": no state of agent " << id << ": " << r.err;
  }
  ::kill(flight.pid(), SIGINT);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(flight.pid(), SIGINT);
  flight.finish(60);
  // A join that heard nobody: was the team still flying then?
  if (HasFailure()) std::cout << "the flight's launcher said:\n" << flight.err();
}

// Bad input: exit 2 with the file and the reason, before any process starts.
TEST(SecureTeam, BadInputIsRefusedBeforeAnythingStarts) {
  TeamPki team("config/five_agent.yaml", {"security.domains=[10, 20]"});
  const std::string perm = team.file("monitor", cdds::kPermissionsFile);
  fs::remove(perm);
  auto args = launch_args("config/five_agent.yaml");
  args.insert(args.end(), {"--secure", "--pki", team.made.dir, "--domain", "15"});
  auto r = run(args, 60);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr(perm + ": missing"));
  fs::copy_file(team.file("sim", cdds::kPermissionsFile), perm);
  r = run(args, 60);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr(perm + ": no grant for CN=monitor,O=Continuum"));
  args.back() = "5";
  r = run(args, 60);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("domain 5 is outside its domains (10..20)"));
  r = run({bin("continuum-launch"), src("config/five_agent.yaml"), "--pki", team.made.dir}, 60);
  EXPECT_EQ(r.status, 2);
  EXPECT_THAT(r.err, HasSubstr("without --secure"));
  // Each node checks its own identity the same way.
  for (const std::vector<std::string>& node :
       {std::vector<std::string>{bin("continuum-agent"), "--id", "3"},
        std::vector<std::string>{bin("continuum-sim")},
        std::vector<std::string>{bin("continuum-monitor"), "--no-live"}}) {
    auto a = node;
    a.insert(a.end(), {"--config", src("config/five_agent.yaml"), "--domain", "12", "--security",
                       team.identity("agent1")});
    r = run(a, 30);
    EXPECT_EQ(r.status, 2) << a[0];
    EXPECT_THAT(r.err, HasSubstr(team.file("agent1", cdds::kCertificateFile) +
                                 ": subject CN=agent1,O=Continuum is not the identity of"))
        << a[0];
  }
  // And the participant itself, for any other program.
  EXPECT_THROW(cdds::Participant(12, "x", team.made.dir + "/nobody"), cdds::DdsError);
}

}  // namespace
