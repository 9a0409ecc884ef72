// The server side of the Foxglove WebSocket protocol (subprotocol
// foxglove.websocket.v1, also answered as foxglove.sdk.v1), without sockets:
// the channel table, each client's subscriptions, the frames it is sent and
// what it sends. The socket layer (continuum-monitor's FoxgloveServer) only
// moves frames between a WebSocket and this class. DDS-free, thread-safe:
// the monitor's thread writes messages, the socket thread connects clients,
// feeds their frames and takes what they are sent.
//
// Server to client: serverInfo (no optional capability), advertise (every
// channel, at connection and when one is added), unadvertise, status, and
// Message Data frames (binary opcode 0x01: u32 subscription id, u64 log time
// in ns, the payload; little-endian). Client to server: subscribe and
// unsubscribe; any other frame (not JSON, not an object, an unknown or
// unsupported op, a subscription to a channel that does not exist or with an
// id in use, any binary frame) is answered with an error status and changes
// nothing.
//
// Slow clients: each client's queue holds at most queue_messages message
// frames and queue_bytes of them; a message that does not fit drops the
// oldest queued messages (counted; the client is told once with a warning
// status), so a writer never waits for a reader. serverInfo and advertise
// frames are never dropped; at most max_status status frames wait per
// client, further ones are dropped.
#pragma once

#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "continuum/record/channel.hpp"

namespace continuum::record {

inline constexpr std::string_view kFoxgloveSubprotocol = "foxglove.websocket.v1";
inline constexpr std::string_view kFoxgloveSdkSubprotocol = "foxglove.sdk.v1";

/// The subprotocol to answer a client's Sec-WebSocket-Protocol header (a
/// comma-separated list): the first one offered that this server speaks;
/// nullopt when it offers none (the server refuses the connection).
std::optional<std::string> choose_subprotocol(std::string_view offered);

struct ListenAddress {
  std::string host = "127.0.0.1";
  std::uint16_t port = 0;
};
/// "PORT" or "HOST:PORT" (HOST an IPv4 address or a name, or [IPv6]); PORT in
/// [1, 65535]. Throws std::invalid_argument saying what is wrong.
ListenAddress parse_listen_address(std::string_view text);

/// A Message Data frame (opcode 0x01).
std::string message_data_frame(std::uint32_t subscription, std::uint64_t log_time_ns,
                               std::span<const std::uint8_t> payload);

struct WsFrame {
  bool binary = false;
  std::string bytes;
};

struct WsOptions {
  std::string name = "continuum-monitor";           ///< serverInfo's name
  std::map<std::string, std::string> metadata;      ///< serverInfo's metadata
  std::string session_id;                           ///< serverInfo's sessionId; empty: none
  std::size_t queue_messages = 4096;                ///< message frames per client
  std::size_t queue_bytes = std::size_t{16} << 20;  ///< bytes of message frames per client
  std::size_t max_status = 32;                      ///< status frames waiting per client
};

struct WsClientStats {
  std::uint64_t sent = 0;          ///< message frames handed to the socket
  std::uint64_t dropped = 0;       ///< message frames dropped: the client read too slowly
  std::uint64_t bad_requests = 0;  ///< frames from the client answered with an error status
  std::size_t queued = 0;          ///< message frames waiting now
  std::size_t subscriptions = 0;
};

class WsProtocol final : public Sink {
 public:
  using ClientId = std::uint64_t;
  explicit WsProtocol(WsOptions opt = {});

  /// Called, outside the lock, whenever a client's queue goes from empty to
  /// not empty: the socket layer then takes its frames. Set it before the
  /// first client connects.
  void set_wake(std::function<void(ClientId)> wake);

  // -- the channels (Sink) --------------------------------------------------
  /// Advertised to every client connected now and later; ids from 1.
  std::uint16_t add_channel(const Channel& c) override;
  /// Queued for every client subscribed to the channel (an unknown channel:
  /// nothing). publish_time_ns is not sent: the protocol has one time.
  void write(std::uint16_t channel, std::uint64_t log_time_ns, std::uint64_t publish_time_ns,
             std::span<const std::uint8_t> data) override;
  /// Unadvertised to every client; their subscriptions to it end and their
  /// queued messages of it are dropped (not counted). Unknown: nothing.
  void remove_channel(std::uint16_t channel);
  /// Whether any client is subscribed to the channel: a writer may skip
  /// building a message no one reads.
  bool subscribed(std::uint16_t channel) const;
  bool wants(std::uint16_t channel) const override { return subscribed(channel); }

  // -- the clients (the socket layer) ---------------------------------------
  /// A client whose handshake succeeded: serverInfo and advertise are queued.
  ClientId connect();
  /// Its subscriptions and queue go. Unknown: nothing.
  void disconnect(ClientId client);
  void on_text(ClientId client, std::string_view text);
  void on_binary(ClientId client, std::span<const std::uint8_t> data);
  /// Up to `max` frames queued for the client, oldest first (none: empty).
  std::vector<WsFrame> take(ClientId client, std::size_t max);

  WsClientStats stats(ClientId client) const;
  std::size_t clients() const;
  /// {clients_now, clients_total, messages_sent, messages_dropped,
  /// bad_requests}: every client's counts since the start.
  nlohmann::json summary() const;

 private:
  struct Queued {
    WsFrame frame;
    bool message = false;  ///< a Message Data frame (may be dropped)
    std::uint32_t subscription = 0;
    bool status = false;  ///< a status frame (at most max_status wait)
  };
  struct Client {
    std::map<std::uint32_t, std::uint16_t> subscriptions;  ///< id -> channel
    std::deque<Queued> queue;
    std::size_t messages = 0, message_bytes = 0, statuses = 0;
    bool told_dropping = false;
    WsClientStats stats;
  };
  enum class Level { kInfo = 0, kWarning = 1, kError = 2 };

  /// Each returns whether the client's queue went from empty to not empty.
  bool push(Client& c, Queued q);
  bool push_status(Client& c, Level level, const std::string& message);
  bool bad(Client& c, const std::string& message);
  /// The front frame, whose bytes (size, moved out already) are sent.
  void pop_front(Client& c, std::size_t size);
  bool subscribe(Client& c, const nlohmann::json& request);
  bool unsubscribe(Client& c, const nlohmann::json& request);
  std::string server_info() const;
  std::string advertise(const std::vector<std::uint16_t>& ids) const;
  void wake_all(const std::vector<ClientId>& ids);

  WsOptions opt_;
  std::function<void(ClientId)> wake_;
  mutable std::mutex mutex_;  ///< guards everything below
  std::map<std::uint16_t, Channel> channels_;
  std::uint16_t next_channel_ = 1;
  std::map<ClientId, Client> clients_;
  ClientId next_client_ = 1;
  WsClientStats gone_;  ///< the counts of disconnected clients
};

}  // namespace continuum::record
