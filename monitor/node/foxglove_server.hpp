// continuum-monitor --foxglove [HOST:]PORT: the flight's channels served live
// over the Foxglove WebSocket protocol (docs/foxglove.md). The protocol is
// record::WsProtocol; this class only owns the sockets: it listens, does each
// client's WebSocket handshake (refused without a Foxglove subprotocol), feeds
// the client's frames to the protocol and sends what the protocol queues for
// it. Everything runs on one thread of its own (Boost.Asio); the monitor's
// thread only writes into the protocol, which never waits for a socket.
// Reads no topic, writes no topic.
#pragma once

#include <memory>
#include <string>

#include "continuum/record/ws_protocol.hpp"

namespace continuum::monitor {

class FoxgloveServer {
 public:
  /// Listens on `at` and starts the server's thread. Throws
  /// std::runtime_error (the address is not valid, or the port is in use).
  /// `protocol` must outlive the server.
  FoxgloveServer(record::WsProtocol& protocol, const record::ListenAddress& at);
  /// Closes every connection and joins the thread.
  ~FoxgloveServer();
  FoxgloveServer(const FoxgloveServer&) = delete;
  FoxgloveServer& operator=(const FoxgloveServer&) = delete;

  /// ws://HOST:PORT, the port the socket is bound to.
  std::string url() const;

  struct Impl;

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace continuum::monitor
