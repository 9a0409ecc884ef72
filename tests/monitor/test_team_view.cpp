// TeamView: the channels it registers and what each sample writes to them,
// on the monitor tests' hand-computable team (tests/monitor/fixture.hpp).
#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "../monitor/fixture.hpp"
#include "continuum/monitor/team_view.hpp"

namespace continuum::record {
namespace {

using nlohmann::json;
namespace mt = monitor::testing;
using monitor::TeamView;
using monitor::to_ns;

struct Captured {
  std::uint16_t channel;
  std::uint64_t log_ns;
  json body;
};

class FakeSink final : public Sink {
 public:
  std::uint16_t add_channel(const Channel& c) override {
    channels.push_back(c);
    return static_cast<std::uint16_t>(channels.size() + 100);  // ids need not start at 1
  }
  void write(std::uint16_t channel, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             std::span<const std::uint8_t> data) override {
    EXPECT_EQ(log_time_ns, publish_time_ns);
    out.push_back({channel, log_time_ns, json::parse(data.begin(), data.end())});
  }
  std::uint16_t id(const std::string& topic) const {
    for (std::size_t i = 0; i < channels.size(); ++i)
      if (channels[i].topic == topic) return static_cast<std::uint16_t>(i + 101);
    ADD_FAILURE() << "no channel " << topic;
    return 0;
  }
  std::vector<Captured> on(const std::string& topic) const {
    std::vector<Captured> r;
    for (const auto& c : out)
      if (c.channel == id(topic)) r.push_back(c);
    return r;
  }
  std::vector<Channel> channels;
  std::vector<Captured> out;
};

// The fixture team at its reference positions (+ shift), at time t.
monitor::Sample sample(double t, std::uint64_t tick, const Vec3& shift = Vec3::Zero(),
                       int moved = -1, const Vec3& moved_by = Vec3::Zero()) {
  monitor::Sample s;
  s.tick = tick;
  s.time_s = t;
  const std::map<int, Vec3> ref = {
      {1, {0, 0, 1.5}}, {2, {4, 0, 1.5}}, {3, {0, 3, 1.5}}, {4, {1, 1, 1.5}}};
  for (const auto& [id, r] : ref) {
    const Vec3 at = r + shift + (id == moved ? moved_by : Vec3::Zero());
    s.agents[id] = mt::agent_at(at, r + shift);
  }
  return s;
}

TEST(TeamView, RegistersFoxgloveAndMarginChannels) {
  const auto cfg = mt::team_config();
  const monitor::Evaluator ev(cfg);
  FakeSink sink;
  TeamView view(sink, ev);
  std::map<std::string, std::string> schema_of;
  for (const auto& c : sink.channels) {
    EXPECT_EQ(c.message_encoding, "json");
    EXPECT_EQ(c.schema.encoding, "jsonschema");
    EXPECT_TRUE(json::accept(c.schema.data)) << c.topic;
    schema_of[c.topic] = c.schema.name;
  }
  EXPECT_EQ(schema_of,
            (std::map<std::string, std::string>{{"/tf", "foxglove.FrameTransforms"},
                                                {"/scene", "foxglove.SceneUpdate"},
                                                {"/monitor/margins", "continuum.TeamMargins"},
                                                {"/monitor/agent/1", "continuum.AgentMargins"},
                                                {"/monitor/agent/2", "continuum.AgentMargins"},
                                                {"/monitor/agent/3", "continuum.AgentMargins"},
                                                {"/monitor/agent/4", "continuum.AgentMargins"},
                                                {"/monitor/log", "foxglove.Log"}}));
}

TEST(TeamView, FramesCarryTheAttitudeWhereItIsKnown) {
  const auto cfg = mt::team_config();
  const monitor::Evaluator ev(cfg);
  FakeSink sink;
  TeamView view(sink, ev);
  auto s = sample(1.0, 0);
  // Half a turn about z, not normalised: the frame's quaternion is.
  s.agents[2].attitude = Quat(0.0, 0.0, 0.0, 2.0);
  view.on_sample(s, ev.evaluate(s, 0.0));
  const auto tf = sink.on("/tf");
  ASSERT_EQ(tf.size(), 1U);
  const json& t = tf[0].body["transforms"];
  EXPECT_EQ(t[1]["child_frame_id"], "agent_2");
  EXPECT_EQ(t[1]["rotation"], (json{{"x", 0.0}, {"y", 0.0}, {"z", 1.0}, {"w", 0.0}}));
  EXPECT_EQ(t[0]["rotation"], (json{{"x", 0.0}, {"y", 0.0}, {"z", 0.0}, {"w", 1.0}}));
}

TEST(TeamView, EverySampleWritesFramesAndMarginsAndTheSceneAtItsPeriod) {
  const auto cfg = mt::team_config();
  const monitor::Evaluator ev(cfg);
  FakeSink sink;
  TeamView view(sink, ev);  // scene every 0.1 s
  for (int k = 0; k < 12; ++k) {
    const double t = 1.0 + k / 60.0;
    const auto s = sample(t, k);
    auto e = ev.evaluate(s, t - 1.0);
    e.judged = true;
    view.on_sample(s, e);
  }
  const auto tf = sink.on("/tf");
  ASSERT_EQ(tf.size(), 12U);
  EXPECT_EQ(tf[0].log_ns, 1'000'000'000U);
  EXPECT_EQ(tf[0].body["transforms"].size(), 4U);
  EXPECT_EQ(tf[0].body["transforms"][3]["child_frame_id"], "agent_4");
  EXPECT_EQ(tf[0].body["transforms"][3]["translation"]["x"], 1.0);
  EXPECT_EQ(sink.on("/monitor/agent/4").size(), 12U);
  // 0.1 s at 60 Hz: samples 0 and 6.
  const auto scenes = sink.on("/scene");
  ASSERT_EQ(scenes.size(), 2U);
  EXPECT_EQ(scenes[1].log_ns, tf[6].log_ns);
  std::map<std::string, json> by_id;
  for (const auto& en : scenes[0].body["entities"]) by_id[en["id"]] = en;
  for (const char* id : {"vehicle/1", "vehicle/4", "leaders", "edges", "region"})
    EXPECT_EQ(by_id.count(id), 1U) << id;
  EXPECT_EQ(by_id["vehicle/4"]["frame_id"], "agent_4");
  EXPECT_EQ(by_id["vehicle/4"]["spheres"][0]["size"]["x"], 0.56);  // 2 epsilon
  EXPECT_NE(by_id["vehicle/1"]["spheres"][0]["color"], by_id["vehicle/4"]["spheres"][0]["color"]);
  EXPECT_EQ(by_id["vehicle/4"]["texts"][0]["text"], "4");
  EXPECT_EQ(by_id["leaders"]["lines"][0]["points"].size(), 6U);      // a triangle's 3 edges
  EXPECT_EQ(by_id["leaders"]["triangles"][0]["points"].size(), 3U);  // and its face
  EXPECT_EQ(by_id["edges"]["lines"][0]["points"].size(), 6U);  // follower 4 to leaders 1, 2, 3
  EXPECT_EQ(by_id["region"]["lines"][0]["points"].size(), 6U);
  // The follower is 1 m from every edge: containment distance 1, margin 1 - epsilon.
  const auto a4 = sink.on("/monitor/agent/4")[0].body;
  EXPECT_NEAR(a4["containment_distance_m"].get<double>(), 1.0, 1e-9);
  EXPECT_NEAR(a4["containment_margin_m"].get<double>(), 0.72, 1e-9);
  EXPECT_NEAR(a4["local_deviation_m"].get<double>(), 0.0, 1e-12);
  EXPECT_EQ(a4["leader"], false);
  const auto team = sink.on("/monitor/margins")[0].body;
  EXPECT_NEAR(team["local_deviation_m"].get<double>(), 0.4, 1e-12);  // delta - 0
  EXPECT_TRUE(team["obstacle_m"].is_null());                         // no obstacles in this team
  EXPECT_GT(team["sigma_min_q"].get<double>(), 0.0);
  EXPECT_EQ(team["judged"], true);
  // Judging began: one event.
  const auto log = sink.on("/monitor/log");
  ASSERT_EQ(log.size(), 1U);
  EXPECT_EQ(log[0].body["message"], "mission phase: judging begins");
}

TEST(TeamView, AViolationIsLoggedOnceAndItsEndOnce) {
  const auto cfg = mt::team_config();
  const monitor::Evaluator ev(cfg);
  FakeSink sink;
  TeamView view(sink, ev);
  auto step = [&](int k, const Vec3& off) {
    const double t = 1.0 + k / 60.0;
    const auto s = sample(t, k, Vec3::Zero(), 4, off);
    auto e = ev.evaluate(s, t - 1.0);
    e.judged = true;
    view.on_sample(s, e);
  };
  step(0, Vec3::Zero());
  step(1, Vec3(0.5, 0, 0));  // 0.5 m off its desired position: delta 0.4 exceeded
  step(2, Vec3(0.5, 0, 0));
  step(3, Vec3::Zero());
  std::vector<std::string> messages;
  for (const auto& c : sink.on("/monitor/log")) messages.push_back(c.body["message"]);
  ASSERT_EQ(messages.size(), 5U);
  EXPECT_EQ(messages[1], "local_deviation constraint violated by agent 4 (margin -0.100 m)");
  EXPECT_EQ(messages[2], "global_deviation constraint violated by agent 4 (margin -0.100 m)");
  EXPECT_EQ(messages[3], "local_deviation constraint holds again for agent 4");
  EXPECT_EQ(sink.on("/monitor/log")[1].body["level"], 3);
  view.on_event(9.5, foxglove::LogLevel::kError, "agent 2 lost");
  const auto last = sink.on("/monitor/log").back();
  EXPECT_EQ(last.log_ns, 9'500'000'000U);
  EXPECT_EQ(last.body["message"], "agent 2 lost");
}

TEST(TeamView, TimesAreNanosecondsClampedAtZero) {
  EXPECT_EQ(to_ns(1.5), 1'500'000'000U);
  EXPECT_EQ(to_ns(-1.0), 0U);
  EXPECT_EQ(to_ns(std::nan("")), 0U);
}

}  // namespace
}  // namespace continuum::record
