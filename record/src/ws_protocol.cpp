#include "continuum/record/ws_protocol.hpp"

#include <charconv>
#include <cstdio>
#include <stdexcept>

namespace continuum::record {

using nlohmann::json;

namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

void put_le(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

// A JSON number that is a whole number in [0, max].
std::optional<std::uint64_t> whole(const json& j, std::uint64_t max) {
  if (j.is_number_unsigned()) {
    const auto v = j.get<std::uint64_t>();
    if (v <= max) return v;
  } else if (j.is_number_integer()) {
    const auto v = j.get<std::int64_t>();
    if (v >= 0 && static_cast<std::uint64_t>(v) <= max) return static_cast<std::uint64_t>(v);
  } else if (j.is_number_float()) {
    const double v = j.get<double>();
    if (v >= 0.0 && v <= static_cast<double>(max) &&
        v == static_cast<double>(static_cast<std::uint64_t>(v)))
      return static_cast<std::uint64_t>(v);
  }
  return std::nullopt;
}

// Ops of the protocol that need a capability this server does not declare.
bool unsupported_op(const std::string& op) {
  for (const char* o : {"advertise", "unadvertise", "getParameters", "setParameters",
                        "subscribeParameterUpdates", "unsubscribeParameterUpdates",
                        "subscribeConnectionGraph", "unsubscribeConnectionGraph", "fetchAsset"})
    if (op == o) return true;
  return false;
}

}  // namespace

std::optional<std::string> choose_subprotocol(std::string_view offered) {
  while (!offered.empty()) {
    const auto comma = offered.find(',');
    const std::string_view one = trim(offered.substr(0, comma));
    if (one == kFoxgloveSubprotocol || one == kFoxgloveSdkSubprotocol) return std::string(one);
    if (comma == std::string_view::npos) break;
    offered.remove_prefix(comma + 1);
  }
  return std::nullopt;
}

ListenAddress parse_listen_address(std::string_view text) {
  ListenAddress a;
  std::string_view port = text;
  if (!text.empty() && text.front() == '[') {
    const auto close = text.find(']');
    if (close == std::string_view::npos || close + 1 >= text.size() || text[close + 1] != ':')
      throw std::invalid_argument("'" + std::string(text) + "': expected [IPv6]:PORT");
    a.host = std::string(text.substr(1, close - 1));
    port = text.substr(close + 2);
  } else if (const auto colon = text.rfind(':'); colon != std::string_view::npos) {
    a.host = std::string(text.substr(0, colon));
    port = text.substr(colon + 1);
    if (a.host.find(':') != std::string::npos)
      throw std::invalid_argument("'" + std::string(text) + "': an IPv6 host goes in brackets");
  }
  if (a.host.empty())
    throw std::invalid_argument("'" + std::string(text) + "': empty host before the port");
  unsigned value = 0;
  const auto [end, ec] = std::from_chars(port.data(), port.data() + port.size(), value);
  if (port.empty() || ec != std::errc() || end != port.data() + port.size() || value < 1 ||
      value > 65535)
    throw std::invalid_argument("'" + std::string(text) +
                                "': the port must be a number in [1, 65535]");
  a.port = static_cast<std::uint16_t>(value);
  return a;
}

std::string message_data_frame(std::uint32_t subscription, std::uint64_t log_time_ns,
                               std::span<const std::uint8_t> payload) {
  std::string out;
  out.reserve(13 + payload.size());
  out.push_back(0x01);
  put_le(out, subscription, 4);
  put_le(out, log_time_ns, 8);
  out.append(reinterpret_cast<const char*>(payload.data()), payload.size());
  return out;
}

WsProtocol::WsProtocol(WsOptions opt) : opt_(std::move(opt)) {}

void WsProtocol::set_wake(std::function<void(ClientId)> wake) {
  std::lock_guard<std::mutex> lock(mutex_);
  wake_ = std::move(wake);
}

void WsProtocol::wake_all(const std::vector<ClientId>& ids) {
  std::function<void(ClientId)> wake;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    wake = wake_;
  }
  if (wake)
    for (const ClientId id : ids) wake(id);
}

std::string WsProtocol::server_info() const {
  json j = {{"op", "serverInfo"},
            {"name", opt_.name},
            {"capabilities", json::array()},
            {"metadata", opt_.metadata}};
  if (!opt_.session_id.empty()) j["sessionId"] = opt_.session_id;
  return j.dump();
}

std::string WsProtocol::advertise(const std::vector<std::uint16_t>& ids) const {
  json channels = json::array();
  for (const std::uint16_t id : ids) {
    const Channel& c = channels_.at(id);
    channels.push_back({{"id", id},
                        {"topic", c.topic},
                        {"encoding", c.message_encoding},
                        {"schemaName", c.schema.name},
                        {"schema", c.schema.data},
                        {"schemaEncoding", c.schema.encoding}});
  }
  return json{{"op", "advertise"}, {"channels", channels}}.dump();
}

bool WsProtocol::push(Client& c, Queued q) {
  const bool was_empty = c.queue.empty();
  if (q.message) {
    const std::size_t size = q.frame.bytes.size();
    if (size > opt_.queue_bytes || opt_.queue_messages == 0) {
      ++c.stats.dropped;
      return false;
    }
    // The oldest message frames go (frames before them are control frames, rare).
    for (auto it = c.queue.begin();
         it != c.queue.end() &&
         (c.messages + 1 > opt_.queue_messages || c.message_bytes + size > opt_.queue_bytes);) {
      if (!it->message) {
        ++it;
        continue;
      }
      --c.messages;
      c.message_bytes -= it->frame.bytes.size();
      it = c.queue.erase(it);
      ++c.stats.dropped;
    }
    ++c.messages;
    c.message_bytes += size;
    c.queue.push_back(std::move(q));
    if (c.stats.dropped > 0 && !c.told_dropping) {
      c.told_dropping = true;
      push_status(c, Level::kWarning,
                  "this client reads more slowly than the flight is served: the oldest queued "
                  "messages are dropped");
    }
  } else {
    c.queue.push_back(std::move(q));
  }
  return was_empty && !c.queue.empty();
}

bool WsProtocol::push_status(Client& c, Level level, const std::string& message) {
  if (c.statuses >= opt_.max_status) return false;
  ++c.statuses;
  return push(
      c, {{false,
           json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump()},
          false,
          0,
          true});
}

bool WsProtocol::bad(Client& c, const std::string& message) {
  ++c.stats.bad_requests;
  return push_status(c, Level::kError, message);
}

void WsProtocol::pop_front(Client& c, std::size_t size) {
  const Queued& q = c.queue.front();
  if (q.message) {
    --c.messages;
    c.message_bytes -= size;
    ++c.stats.sent;
  } else if (q.status) {
    --c.statuses;
  }
  c.queue.pop_front();
}

std::uint16_t WsProtocol::add_channel(const Channel& ch) {
  std::vector<ClientId> woken;
  std::uint16_t id = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (next_channel_ == 0) throw std::length_error("WsProtocol: more than 65535 channels");
    id = next_channel_++;
    channels_[id] = ch;
    const std::string frame = advertise({id});
    for (auto& [cid, c] : clients_)
      if (push(c, {{false, frame}, false, 0})) woken.push_back(cid);
  }
  wake_all(woken);
  return id;
}

void WsProtocol::remove_channel(std::uint16_t channel) {
  std::vector<ClientId> woken;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    if (channels_.erase(channel) == 0) return;
    const std::string frame =
        json{{"op", "unadvertise"}, {"channelIds", json::array({channel})}}.dump();
    for (auto& [cid, c] : clients_) {
      for (auto it = c.subscriptions.begin(); it != c.subscriptions.end();) {
        if (it->second != channel) {
          ++it;
          continue;
        }
        const std::uint32_t sub = it->first;
        for (auto q = c.queue.begin(); q != c.queue.end();) {
          if (q->message && q->subscription == sub) {
            --c.messages;
            c.message_bytes -= q->frame.bytes.size();
            q = c.queue.erase(q);
          } else {
            ++q;
          }
        }
        it = c.subscriptions.erase(it);
      }
      if (push(c, {{false, frame}, false, 0})) woken.push_back(cid);
    }
  }
  wake_all(woken);
}

bool WsProtocol::subscribed(std::uint16_t channel) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [_, c] : clients_)
    for (const auto& [sub, ch] : c.subscriptions)
      if (ch == channel) return true;
  return false;
}

void WsProtocol::write(std::uint16_t channel, std::uint64_t log_time_ns, std::uint64_t,
                       std::span<const std::uint8_t> data) {
  std::vector<ClientId> woken;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    for (auto& [cid, c] : clients_)
      for (const auto& [sub, ch] : c.subscriptions)
        if (ch == channel &&
            push(c, {{true, message_data_frame(sub, log_time_ns, data)}, true, sub}))
          woken.push_back(cid);
  }
  wake_all(woken);
}

WsProtocol::ClientId WsProtocol::connect() {
  ClientId id = 0;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    id = next_client_++;
    Client& c = clients_[id];
    c.queue.push_back({{false, server_info()}, false, 0});
    std::vector<std::uint16_t> ids;
    for (const auto& [cid, _] : channels_) ids.push_back(cid);
    if (!ids.empty()) c.queue.push_back({{false, advertise(ids)}, false, 0});
  }
  wake_all({id});
  return id;
}

void WsProtocol::disconnect(ClientId client) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = clients_.find(client);
  if (it == clients_.end()) return;
  gone_.sent += it->second.stats.sent;
  gone_.dropped += it->second.stats.dropped;
  gone_.bad_requests += it->second.stats.bad_requests;
  clients_.erase(it);
}

bool WsProtocol::subscribe(Client& c, const json& request) {
  const auto subs = request.find("subscriptions");
  if (subs == request.end() || !subs->is_array())
    return bad(c, "subscribe: 'subscriptions' must be an array");
  bool woke = false;
  for (const json& s : *subs) {
    const auto id =
        s.is_object() && s.contains("id") ? whole(s["id"], 0xffffffffULL) : std::nullopt;
    const auto ch =
        s.is_object() && s.contains("channelId") ? whole(s["channelId"], 0xffff) : std::nullopt;
    if (!id || !ch) {
      woke |= bad(c, "subscribe: each subscription needs a whole 'id' and 'channelId'");
      continue;
    }
    const auto channel = static_cast<std::uint16_t>(*ch);
    if (channels_.count(channel) == 0) {
      woke |= bad(c, "subscribe: no channel " + std::to_string(*ch));
      continue;
    }
    const auto sub = static_cast<std::uint32_t>(*id);
    if (c.subscriptions.count(sub)) {
      woke |= bad(c, "subscribe: subscription id " + std::to_string(sub) + " is in use");
      continue;
    }
    bool already = false;
    for (const auto& [_, other] : c.subscriptions) already |= other == channel;
    if (already) {
      woke |= bad(c, "subscribe: channel " + std::to_string(channel) +
                         " is subscribed already (one subscription per channel)");
      continue;
    }
    c.subscriptions[sub] = channel;
  }
  return woke;
}

bool WsProtocol::unsubscribe(Client& c, const json& request) {
  const auto ids = request.find("subscriptionIds");
  if (ids == request.end() || !ids->is_array())
    return bad(c, "unsubscribe: 'subscriptionIds' must be an array");
  bool woke = false;
  for (const json& j : *ids) {
    const auto id = whole(j, 0xffffffffULL);
    if (!id || c.subscriptions.erase(static_cast<std::uint32_t>(*id)) == 0) {
      woke |= bad(c, "unsubscribe: no subscription " + j.dump());
      continue;
    }
    // Its queued messages would name a subscription the client has ended.
    for (auto q = c.queue.begin(); q != c.queue.end();) {
      if (q->message && q->subscription == *id) {
        --c.messages;
        c.message_bytes -= q->frame.bytes.size();
        q = c.queue.erase(q);
      } else {
        ++q;
      }
    }
  }
  return woke;
}

void WsProtocol::on_text(ClientId client, std::string_view text) {
  bool woke = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = clients_.find(client);
    if (it == clients_.end()) return;
    Client& c = it->second;
    const json request = json::parse(text, nullptr, /*allow_exceptions=*/false);
    if (request.is_discarded()) {
      woke = bad(c, "not JSON");
    } else if (!request.is_object() || !request.contains("op") || !request["op"].is_string()) {
      woke = bad(c, "not a JSON object with a string 'op'");
    } else {
      const std::string op = request["op"].get<std::string>();
      if (op == "subscribe")
        woke = subscribe(c, request);
      else if (op == "unsubscribe")
        woke = unsubscribe(c, request);
      else if (unsupported_op(op))
        woke = bad(c, "op '" + op + "' is not supported (this server declares no capability)");
      else
        woke = bad(c, "unknown op '" + op.substr(0, 64) + "'");
    }
  }
  if (woke) wake_all({client});
}

void WsProtocol::on_binary(ClientId client, std::span<const std::uint8_t> data) {
  bool woke = false;
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = clients_.find(client);
    if (it == clients_.end()) return;
    char op[8];
    std::snprintf(op, sizeof op, "0x%02x", data.empty() ? 0u : unsigned{data[0]});
    woke = bad(it->second, data.empty() ? std::string("empty binary frame")
                                        : "binary op " + std::string(op) +
                                              " is not supported (this server declares no "
                                              "capability)");
  }
  if (woke) wake_all({client});
}

std::vector<WsFrame> WsProtocol::take(ClientId client, std::size_t max) {
  std::vector<WsFrame> out;
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = clients_.find(client);
  if (it == clients_.end()) return out;
  Client& c = it->second;
  while (!c.queue.empty() && out.size() < max) {
    WsFrame f = std::move(c.queue.front().frame);
    pop_front(c, f.bytes.size());
    out.push_back(std::move(f));
  }
  return out;
}

WsClientStats WsProtocol::stats(ClientId client) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = clients_.find(client);
  if (it == clients_.end()) return {};
  WsClientStats s = it->second.stats;
  s.queued = it->second.messages;
  s.subscriptions = it->second.subscriptions.size();
  return s;
}

std::size_t WsProtocol::clients() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return clients_.size();
}

json WsProtocol::summary() const {
  std::lock_guard<std::mutex> lock(mutex_);
  WsClientStats all = gone_;
  for (const auto& [_, c] : clients_) {
    all.sent += c.stats.sent;
    all.dropped += c.stats.dropped;
    all.bad_requests += c.stats.bad_requests;
  }
  return {{"clients_now", clients_.size()},
          {"clients_total", next_client_ - 1},
          {"messages_sent", all.sent},
          {"messages_dropped", all.dropped},
          {"bad_requests", all.bad_requests}};
}

}  // namespace continuum::record
