#include "foxglove_server.hpp"

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <cstdio>
#include <map>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace continuum::monitor {

namespace net = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = net::ip::tcp;
using ClientId = record::WsProtocol::ClientId;

namespace {

// Frames taken from the protocol at once: its queue keeps the rest, and
// drops from it, while these are on their way.
constexpr std::size_t kBatch = 64;
// A client frame larger than this closes its connection (a subscribe of
// every channel is a few kB).
constexpr std::size_t kMaxClientFrame = std::size_t{1} << 20;

}  // namespace

class Connection;

struct FoxgloveServer::Impl {
  Impl(record::WsProtocol& p) : protocol(p) {}
  void accept();
  void wake(ClientId id);

  record::WsProtocol& protocol;
  net::io_context ioc{1};
  // The thread runs until the server goes, clients or not.
  net::executor_work_guard<net::io_context::executor_type> work{ioc.get_executor()};
  tcp::acceptor acceptor{ioc};
  std::string url;
  std::mutex mutex;  ///< guards connections (the monitor's thread wakes them)
  std::map<ClientId, std::weak_ptr<Connection>> connections;
  std::thread thread;
};

// One client, on the server's thread only.
class Connection : public std::enable_shared_from_this<Connection> {
 public:
  Connection(FoxgloveServer::Impl& server, tcp::socket s) : server_(server), ws_(std::move(s)) {}

  void start() {
    http::async_read(ws_.next_layer(), in_, request_,
                     [self = shared_from_this()](beast::error_code ec, std::size_t) {
                       if (!ec) self->on_request();
                     });
  }

  /// Sends what the protocol queued, one frame at a time.
  void pump() {
    if (writing_ || closed_) return;
    if (next_ == out_.size()) {
      out_ = server_.protocol.take(id_, kBatch);
      next_ = 0;
      if (out_.empty()) return;
    }
    writing_ = true;
    const record::WsFrame& f = out_[next_];
    ws_.binary(f.binary);
    ws_.async_write(net::buffer(f.bytes),
                    [self = shared_from_this()](beast::error_code ec, std::size_t) {
                      self->writing_ = false;
                      if (ec) return self->close();
                      ++self->next_;
                      self->pump();
                    });
  }

 private:
  void on_request() {
    if (!websocket::is_upgrade(request_))
      return refuse(
          "continuum-monitor serves the Foxglove WebSocket protocol: connect a "
          "WebSocket client (Foxglove, Lichtblick) offering foxglove.websocket.v1\n");
    const auto offered = request_[http::field::sec_websocket_protocol];
    const auto chosen =
        record::choose_subprotocol(std::string_view(offered.data(), offered.size()));
    if (!chosen)
      return refuse(
          "no subprotocol this server speaks was offered: foxglove.websocket.v1 or "
          "foxglove.sdk.v1\n");
    ws_.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
    const std::string answer = *chosen;
    ws_.set_option(websocket::stream_base::decorator([answer](websocket::response_type& res) {
      res.set(http::field::sec_websocket_protocol, answer);
      res.set(http::field::server, "continuum-monitor");
    }));
    ws_.read_message_max(kMaxClientFrame);
    ws_.async_accept(request_, [self = shared_from_this()](beast::error_code ec) {
      if (!ec) self->on_open();
    });
  }

  void refuse(const std::string& why) {
    auto res = std::make_shared<http::response<http::string_body>>(http::status::bad_request,
                                                                   request_.version());
    res->set(http::field::content_type, "text/plain");
    res->keep_alive(false);
    res->body() = why;
    res->prepare_payload();
    http::async_write(ws_.next_layer(), *res,
                      [self = shared_from_this(), res](beast::error_code, std::size_t) {
                        beast::error_code ignored;
                        self->ws_.next_layer().shutdown(tcp::socket::shutdown_both, ignored);
                      });
  }

  void on_open() {
    id_ = server_.protocol.connect();
    {
      std::lock_guard<std::mutex> lock(server_.mutex);
      server_.connections[id_] = weak_from_this();
    }
    read();
    pump();  // serverInfo and advertise: queued before the wake could find us
  }

  void read() {
    ws_.async_read(in_, [self = shared_from_this()](beast::error_code ec, std::size_t) {
      if (ec) return self->close();
      const auto data = self->in_.cdata();
      const auto* p = static_cast<const std::uint8_t*>(data.data());
      if (self->ws_.got_text())
        self->server_.protocol.on_text(
            self->id_, std::string_view(reinterpret_cast<const char*>(p), data.size()));
      else
        self->server_.protocol.on_binary(self->id_, std::span(p, data.size()));
      self->in_.consume(self->in_.size());
      self->read();
    });
  }

  void close() {
    if (closed_) return;
    closed_ = true;
    {
      std::lock_guard<std::mutex> lock(server_.mutex);
      server_.connections.erase(id_);
    }
    server_.protocol.disconnect(id_);
    beast::error_code ignored;
    ws_.next_layer().close(ignored);  // the other pending operation ends aborted
  }

  FoxgloveServer::Impl& server_;
  websocket::stream<tcp::socket> ws_;
  beast::flat_buffer in_;
  http::request<http::string_body> request_;
  ClientId id_ = 0;
  std::vector<record::WsFrame> out_;
  std::size_t next_ = 0;
  bool writing_ = false, closed_ = false;
};

void FoxgloveServer::Impl::accept() {
  acceptor.async_accept([this](beast::error_code ec, tcp::socket s) {
    if (ec == net::error::operation_aborted) return;
    if (ec) {
      // Out of file descriptors, say: trying again at once would spin.
      std::fprintf(stderr,
                   "continuum-monitor: --foxglove: accepting a client failed (%s); no "
                   "more clients are accepted\n",
                   ec.message().c_str());
      return;
    }
    std::make_shared<Connection>(*this, std::move(s))->start();
    accept();
  });
}

void FoxgloveServer::Impl::wake(ClientId id) {
  std::shared_ptr<Connection> c;
  {
    std::lock_guard<std::mutex> lock(mutex);
    const auto it = connections.find(id);
    if (it != connections.end()) c = it->second.lock();
  }
  if (c) net::post(ioc, [c] { c->pump(); });
}

FoxgloveServer::FoxgloveServer(record::WsProtocol& protocol, const record::ListenAddress& at)
    : impl_(std::make_unique<Impl>(protocol)) {
  const std::string where =
      (at.host.find(':') != std::string::npos ? "[" + at.host + "]" : at.host) + ":" +
      std::to_string(at.port);
  try {
    tcp::resolver resolver(impl_->ioc);
    const auto endpoints = resolver.resolve(
        at.host, std::to_string(at.port), tcp::resolver::passive | tcp::resolver::numeric_service);
    const tcp::endpoint ep = endpoints.begin()->endpoint();
    impl_->acceptor.open(ep.protocol());
    // A previous run's connections in TIME_WAIT do not hold the port; a
    // process listening on it does.
    impl_->acceptor.set_option(net::socket_base::reuse_address(true));
    impl_->acceptor.bind(ep);
    impl_->acceptor.listen();
    const tcp::endpoint bound = impl_->acceptor.local_endpoint();
    const std::string host = bound.address().to_string();
    impl_->url = "ws://" + (bound.address().is_v6() ? "[" + host + "]" : host) + ":" +
                 std::to_string(bound.port());
  } catch (const boost::system::system_error& e) {
    throw std::runtime_error("--foxglove " + where +
                             ": cannot listen there: " + e.code().message());
  }
  protocol.set_wake([impl = impl_.get()](ClientId id) { impl->wake(id); });
  impl_->accept();
  impl_->thread = std::thread([impl = impl_.get()] { impl->ioc.run(); });
}

FoxgloveServer::~FoxgloveServer() {
  impl_->protocol.set_wake({});
  impl_->ioc.stop();
  impl_->thread.join();
  // The connections go with the io_context's pending handlers; the protocol
  // forgets them.
  std::lock_guard<std::mutex> lock(impl_->mutex);
  for (const auto& [id, _] : impl_->connections) impl_->protocol.disconnect(id);
}

std::string FoxgloveServer::url() const { return impl_->url; }

}  // namespace continuum::monitor
