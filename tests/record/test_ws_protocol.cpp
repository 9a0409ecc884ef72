// The Foxglove WebSocket protocol without sockets: what a client is sent,
// what it may send, and what a slow client loses.
#include <gtest/gtest.h>

#include <cstring>

#include "continuum/record/foxglove.hpp"
#include "continuum/record/ws_protocol.hpp"

namespace continuum::record {
namespace {

using nlohmann::json;

Channel json_ch(const std::string& topic) {
  return foxglove::json_channel(topic, "test.Value", json{{"type", "object"}});
}

std::vector<std::uint8_t> bytes(const std::string& s) { return {s.begin(), s.end()}; }

// Every text frame queued for the client, parsed; binary frames skipped.
std::vector<json> texts(WsProtocol& p, WsProtocol::ClientId c) {
  std::vector<json> out;
  for (const WsFrame& f : p.take(c, 100000))
    if (!f.binary) out.push_back(json::parse(f.bytes));
  return out;
}

std::uint64_t le(const std::string& b, std::size_t at, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= std::uint64_t{static_cast<unsigned char>(b[at + i])} << (8 * i);
  return v;
}

TEST(WsSubprotocol, ChoosesTheFirstFoxgloveOneOffered) {
  EXPECT_EQ(choose_subprotocol("foxglove.websocket.v1"), "foxglove.websocket.v1");
  EXPECT_EQ(choose_subprotocol("chat, foxglove.sdk.v1 ,foxglove.websocket.v1"), "foxglove.sdk.v1");
  EXPECT_EQ(choose_subprotocol(" foxglove.websocket.v1,foxglove.sdk.v1"), "foxglove.websocket.v1");
  EXPECT_FALSE(choose_subprotocol(""));
  EXPECT_FALSE(choose_subprotocol("chat,foxglove.websocket.v2"));
  EXPECT_FALSE(choose_subprotocol(","));
}

TEST(WsListenAddress, PortAloneBindsLoopback) {
  const ListenAddress a = parse_listen_address("8765");
  EXPECT_EQ(a.host, "127.0.0.1");
  EXPECT_EQ(a.port, 8765);
  const ListenAddress b = parse_listen_address("0.0.0.0:1");
  EXPECT_EQ(b.host, "0.0.0.0");
  EXPECT_EQ(b.port, 1);
  const ListenAddress c = parse_listen_address("[::1]:65535");
  EXPECT_EQ(c.host, "::1");
  EXPECT_EQ(c.port, 65535);
  EXPECT_EQ(parse_listen_address("localhost:9000").host, "localhost");
}

TEST(WsListenAddress, BadAddressesSayWhy) {
  for (const char* bad : {"", "0", "65536", "-1", "87a65", "host:", ":8765", "::1:8765", "[::1]",
                          "[::1]8765", "8765 ", "99999999999"})
    EXPECT_THROW(parse_listen_address(bad), std::invalid_argument) << bad;
}

TEST(WsFrames, MessageDataIsOpcodeSubscriptionTimeAndPayloadLittleEndian) {
  const std::vector<std::uint8_t> payload{0xde, 0xad};
  const std::string f = message_data_frame(0x01020304u, 0x1122334455667788ULL, payload);
  ASSERT_EQ(f.size(), 1u + 4u + 8u + 2u);
  EXPECT_EQ(f[0], 0x01);
  EXPECT_EQ(le(f, 1, 4), 0x01020304u);
  EXPECT_EQ(le(f, 5, 8), 0x1122334455667788ULL);
  EXPECT_EQ(static_cast<unsigned char>(f[13]), 0xde);
  EXPECT_EQ(static_cast<unsigned char>(f[14]), 0xad);
}

Channel cdr_ch(const std::string& topic) {
  return {topic, "cdr", {"continuum::msg::AgentState", "omgidl", "module continuum {};"}};
}

TEST(WsProtocol, ANewClientGetsServerInfoThenEveryChannel) {
  WsOptions opt;
  opt.session_id = "s1";
  opt.metadata = {{"config", "five_agent.yaml"}};
  WsProtocol p(opt);
  EXPECT_EQ(p.add_channel(cdr_ch("continuum/agent/1/state")), 1);
  EXPECT_EQ(p.add_channel(json_ch("/scene")), 2);
  const auto c = p.connect();
  const auto t = texts(p, c);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0]["op"], "serverInfo");
  EXPECT_EQ(t[0]["name"], "continuum-monitor");
  EXPECT_EQ(t[0]["capabilities"], json::array());
  EXPECT_EQ(t[0]["sessionId"], "s1");
  EXPECT_EQ(t[0]["metadata"]["config"], "five_agent.yaml");
  EXPECT_EQ(t[1]["op"], "advertise");
  ASSERT_EQ(t[1]["channels"].size(), 2u);
  const json& state = t[1]["channels"][0];
  EXPECT_EQ(state["id"], 1);
  EXPECT_EQ(state["topic"], "continuum/agent/1/state");
  EXPECT_EQ(state["encoding"], "cdr");
  EXPECT_EQ(state["schemaName"], "continuum::msg::AgentState");
  EXPECT_EQ(state["schemaEncoding"], "omgidl");
  EXPECT_EQ(state["schema"], "module continuum {};");
  EXPECT_EQ(t[1]["channels"][1]["encoding"], "json");
  EXPECT_EQ(t[1]["channels"][1]["schemaEncoding"], "jsonschema");
  EXPECT_TRUE(p.take(c, 10).empty());
}

TEST(WsProtocol, AChannelAddedLaterIsAdvertisedAndARemovedOneUnadvertised) {
  WsProtocol p;
  const auto c = p.connect();
  EXPECT_EQ(texts(p, c).size(), 1u);  // serverInfo alone: no channel yet
  const auto id = p.add_channel(json_ch("/tf"));
  auto t = texts(p, c);
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0]["op"], "advertise");
  EXPECT_EQ(t[0]["channels"][0]["id"], id);
  p.on_text(c, R"({"op":"subscribe","subscriptions":[{"id":7,"channelId":1}]})");
  p.write(id, 5, 5, bytes("x"));
  p.remove_channel(id);
  t = texts(p, c);  // the queued message went with its channel
  ASSERT_EQ(t.size(), 1u);
  EXPECT_EQ(t[0], (json{{"op", "unadvertise"}, {"channelIds", {id}}}));
  p.write(id, 6, 6, bytes("y"));
  EXPECT_TRUE(p.take(c, 10).empty());
  EXPECT_FALSE(p.subscribed(id));
  EXPECT_EQ(p.stats(c).subscriptions, 0u);
}

TEST(WsProtocol, ASubscribedClientGetsMessageDataOfItsSubscriptionOnly) {
  WsProtocol p;
  const auto a = p.add_channel(json_ch("/a"));
  const auto b = p.add_channel(json_ch("/b"));
  const auto c = p.connect();
  texts(p, c);
  p.write(a, 1, 1, bytes("before"));  // not subscribed yet
  EXPECT_FALSE(p.subscribed(a));
  EXPECT_FALSE(p.wants(a));
  p.on_text(c, R"({"op":"subscribe","subscriptions":[{"id":40,"channelId":1}]})");
  EXPECT_TRUE(p.subscribed(a));
  EXPECT_TRUE(p.wants(a));
  EXPECT_FALSE(p.subscribed(b));
  p.write(a, 2'000'000'000ULL, 0, bytes("{\"v\":1}"));
  p.write(b, 3, 3, bytes("other"));
  const auto f = p.take(c, 10);
  ASSERT_EQ(f.size(), 1u);
  EXPECT_TRUE(f[0].binary);
  EXPECT_EQ(f[0].bytes, message_data_frame(40, 2'000'000'000ULL, bytes("{\"v\":1}")));
  EXPECT_EQ(p.stats(c).sent, 1u);
  p.on_text(c, R"({"op":"unsubscribe","subscriptionIds":[40]})");
  p.write(a, 4, 4, bytes("after"));
  EXPECT_TRUE(p.take(c, 10).empty());
}

TEST(WsProtocol, EveryClientHasItsOwnSubscriptionIds) {
  WsProtocol p;
  const auto a = p.add_channel(json_ch("/a"));
  const auto c1 = p.connect(), c2 = p.connect();
  texts(p, c1);
  texts(p, c2);
  p.on_text(c1, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})");
  p.on_text(c2, R"({"op":"subscribe","subscriptions":[{"id":9,"channelId":1}]})");
  p.write(a, 10, 10, bytes("m"));
  EXPECT_EQ(p.take(c1, 10).at(0).bytes, message_data_frame(1, 10, bytes("m")));
  EXPECT_EQ(p.take(c2, 10).at(0).bytes, message_data_frame(9, 10, bytes("m")));
  p.disconnect(c1);
  p.write(a, 11, 11, bytes("n"));
  EXPECT_TRUE(p.take(c1, 10).empty());
  EXPECT_EQ(p.take(c2, 10).size(), 1u);
  EXPECT_EQ(p.clients(), 1u);
  const json s = p.summary();
  EXPECT_EQ(s["clients_now"], 1);
  EXPECT_EQ(s["clients_total"], 2);
  EXPECT_EQ(s["messages_sent"], 3);
}

TEST(WsProtocol, GarbageIsAnsweredWithAnErrorStatusAndChangesNothing) {
  WsProtocol p;
  const auto a = p.add_channel(json_ch("/a"));
  const auto c = p.connect();
  texts(p, c);
  const std::vector<std::string> garbage{
      "",
      "{",
      "\xff\xfe",
      "[1,2]",
      "42",
      R"({"op":3})",
      R"({"no":"op"})",
      R"({"op":"launch"})",
      R"({"op":"getParameters","parameterNames":[]})",
      R"({"op":"subscribe"})",
      R"({"op":"subscribe","subscriptions":{"id":1}})",
      R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":99}]})",
      R"({"op":"subscribe","subscriptions":[{"id":-1,"channelId":1}]})",
      R"({"op":"subscribe","subscriptions":[{"id":1.5,"channelId":1}]})",
      R"({"op":"subscribe","subscriptions":[{"id":"1","channelId":1}]})",
      R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":70000}]})",
      R"({"op":"subscribe","subscriptions":[7]})",
      R"({"op":"unsubscribe","subscriptionIds":[5]})",
      R"({"op":"unsubscribe","subscriptionIds":"5"})"};
  for (const std::string& g : garbage) {
    p.on_text(c, g);
    const auto t = texts(p, c);
    ASSERT_EQ(t.size(), 1u) << g;
    EXPECT_EQ(t[0]["op"], "status") << g;
    EXPECT_EQ(t[0]["level"], 2) << g;
    EXPECT_TRUE(t[0]["message"].is_string()) << g;
  }
  p.on_binary(c, bytes("\x01garbage"));
  p.on_binary(c, {});
  EXPECT_EQ(texts(p, c).size(), 2u);
  EXPECT_EQ(p.stats(c).bad_requests, garbage.size() + 2);
  EXPECT_EQ(p.stats(c).subscriptions, 0u);
  // The client is still served.
  p.on_text(c, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})");
  p.write(a, 1, 1, bytes("m"));
  EXPECT_EQ(p.take(c, 10).size(), 1u);
  // A second subscription to one channel, or a reused id, is refused; the first holds.
  p.add_channel(json_ch("/b"));
  texts(p, c);
  p.on_text(
      c, R"({"op":"subscribe","subscriptions":[{"id":2,"channelId":1},{"id":1,"channelId":2}]})");
  EXPECT_EQ(texts(p, c).size(), 2u);
  EXPECT_EQ(p.stats(c).subscriptions, 1u);
  // Frames for a client that is gone change nothing.
  p.on_text(999, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})");
  p.on_binary(999, bytes("x"));
  EXPECT_TRUE(p.take(999, 10).empty());
}

TEST(WsProtocol, ASlowClientLosesTheOldestMessagesAndIsToldOnce) {
  WsOptions opt;
  opt.queue_messages = 3;
  WsProtocol p(opt);
  const auto a = p.add_channel(json_ch("/a"));
  const auto c = p.connect();
  texts(p, c);
  p.on_text(c, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})");
  for (std::uint64_t t = 1; t <= 10; ++t) p.write(a, t, t, bytes("m"));
  EXPECT_EQ(p.stats(c).dropped, 7u);
  EXPECT_EQ(p.stats(c).queued, 3u);
  const auto f = p.take(c, 100);
  ASSERT_EQ(f.size(), 4u);  // one warning, the newest three messages in order
  std::vector<std::uint64_t> times;
  int warnings = 0;
  for (const WsFrame& w : f) {
    if (w.binary) {
      times.push_back(le(w.bytes, 5, 8));
    } else {
      EXPECT_EQ(json::parse(w.bytes)["level"], 1);
      ++warnings;
    }
  }
  EXPECT_EQ(warnings, 1);
  EXPECT_EQ(times, (std::vector<std::uint64_t>{8, 9, 10}));
  for (std::uint64_t t = 11; t <= 20; ++t) p.write(a, t, t, bytes("m"));
  EXPECT_EQ(p.stats(c).dropped, 14u);
  for (const WsFrame& w : p.take(c, 100)) EXPECT_TRUE(w.binary);  // told once only
  EXPECT_EQ(p.summary()["messages_dropped"], 14);
}

TEST(WsProtocol, TheQueueIsBoundedInBytesToo) {
  WsOptions opt;
  opt.queue_bytes = 100;
  WsProtocol p(opt);
  const auto a = p.add_channel(json_ch("/a"));
  const auto c = p.connect();
  texts(p, c);
  p.on_text(c, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})");
  const std::string forty(40 - 13, 'x');  // 40-byte frames
  for (int i = 0; i < 5; ++i) p.write(a, i, i, bytes(forty));
  EXPECT_EQ(p.stats(c).queued, 2u);
  EXPECT_EQ(p.stats(c).dropped, 3u);
  p.write(a, 9, 9, bytes(std::string(200, 'y')));  // larger than the queue: itself dropped
  EXPECT_EQ(p.stats(c).dropped, 4u);
  EXPECT_EQ(p.stats(c).queued, 2u);
  // What is taken frees its room: a client that keeps up loses nothing.
  for (int i = 0; i < 100; ++i) {
    EXPECT_EQ(p.take(c, 100).size(), i == 0 ? 3u : 2u);  // the first: the drop warning too
    p.write(a, i, i, bytes(forty));
    p.write(a, i, i, bytes(forty));
  }
  EXPECT_EQ(p.stats(c).dropped, 4u);
}

TEST(WsProtocol, ServerInfoAndAdvertiseAreNeverDroppedAndStatusesAreBounded) {
  WsOptions opt;
  opt.queue_messages = 1;
  opt.max_status = 4;
  WsProtocol p(opt);
  const auto c = p.connect();
  for (int i = 0; i < 3; ++i) p.add_channel(json_ch("/c" + std::to_string(i)));
  for (int i = 0; i < 50; ++i) p.on_text(c, "garbage");
  const auto t = texts(p, c);
  ASSERT_EQ(t.size(), 1u + 3u + 4u);
  EXPECT_EQ(t[0]["op"], "serverInfo");
  for (int i = 1; i <= 3; ++i) EXPECT_EQ(t[i]["op"], "advertise");
  for (int i = 4; i < 8; ++i) EXPECT_EQ(t[i]["op"], "status");
  EXPECT_EQ(p.stats(c).bad_requests, 50u);
  p.on_text(c, "garbage");  // the statuses were taken: room again
  EXPECT_EQ(texts(p, c).size(), 1u);
}

TEST(WsProtocol, WakesTheSocketWhenAQueueStopsBeingEmpty) {
  WsProtocol p;
  std::vector<WsProtocol::ClientId> woken;
  p.set_wake([&](WsProtocol::ClientId id) { woken.push_back(id); });
  const auto a = p.add_channel(json_ch("/a"));
  const auto c = p.connect();
  EXPECT_EQ(woken, (std::vector<WsProtocol::ClientId>{c}));
  p.on_text(c, R"({"op":"subscribe","subscriptions":[{"id":1,"channelId":1}]})");
  p.write(a, 1, 1, bytes("m"));  // queue not empty yet: no new wake
  EXPECT_EQ(woken.size(), 1u);
  p.take(c, 100);
  p.write(a, 2, 2, bytes("m"));
  EXPECT_EQ(woken.size(), 2u);
  p.take(c, 1);
  p.on_text(c, "bad");
  EXPECT_EQ(woken.size(), 3u);
}

}  // namespace
}  // namespace continuum::record
