// The desk's server: the accept loop, the tick that streams the feed to every browser, and the
// WebSocket sessions (Boost.Beast here and in desk_http_session.cpp only).
#include "rt/cell/desk/desk_server.hpp"

#include <pthread.h>
#include <spdlog/spdlog.h>

#include <deque>

#include "rt/cell/desk/desk_server_impl.hpp"

namespace rac::cell::desk {

// ---- WebSocket -------------------------------------------------------------------------

class WsSession : public std::enable_shared_from_this<WsSession> {
 public:
  WsSession(DeskServer::Impl& s, tcp::socket socket) : s_(s), ws_(std::move(socket)) {
    bump(s_.n.open);
  }
  WsSession(const WsSession&) = delete;
  WsSession& operator=(const WsSession&) = delete;
  ~WsSession() {
    s_.n.open.fetch_sub(1);
    if (accepted_) s_.n.ws_clients.fetch_sub(1);
  }

  void run(http::request<http::empty_body> request) {
    request_ = std::move(request);
    auto timeouts = websocket::stream_base::timeout::suggested(beast::role_type::server);
    timeouts.handshake_timeout = s_.cfg.io_timeout;
    timeouts.idle_timeout = 3 * s_.cfg.io_timeout;  // pinged at half: a dead browser goes
    ws_.set_option(timeouts);
    ws_.read_message_max(s_.cfg.max_frame_bytes);
    ws_.async_accept(request_, [self = shared_from_this()](error_code ec) { self->on_accept(ec); });
  }

  /// Queues `m`; a browser already max_queued_messages behind is dropped instead.
  void send(const Message& m) {
    if (closing_) return;
    if (queue_.size() >= s_.cfg.max_queued_messages) {
      bump(s_.n.ws_dropped);
      closing_ = true;
      beast::get_lowest_layer(ws_).close();  // cancels the stuck write; the session ends
      return;
    }
    queue_.push_back(m);
    if (!writing_) do_write();
  }

 private:
  void on_accept(error_code ec) {
    if (ec) return;
    accepted_ = true;
    bump(s_.n.ws_clients);
    s_.add_client(shared_from_this());
    do_read();
  }

  void do_read() {
    ws_.async_read(in_,
                   [self = shared_from_this()](error_code ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(error_code ec) {
    if (ec == websocket::error::message_too_big) {
      bump(s_.n.ws_bad_frames);  // Beast closes with 1009 "too big"
      return;
    }
    if (ec) return;
    const std::string frame = beast::buffers_to_string(in_.data());
    in_.consume(in_.size());
    send(std::make_shared<const std::string>(run_command(frame)));
    do_read();
  }

  std::string run_command(const std::string& frame) {
    DeskCommand command;
    try {
      command = parse_desk_command(frame);
    } catch (const DeskError& e) {
      bump(s_.n.ws_bad_frames);
      return reply_message("", false, std::string("desk: ") + e.what());
    }
    if (auto refusal = refuse_desk_command(command, s_.cfg.token)) {
      bump(s_.n.commands_refused);
      return reply_message(command.words[0], false, "desk: " + *refusal);
    }
    bump(s_.n.commands_run);
    const console::Reply r = s_.hooks.command(command.words);
    return reply_message(command.words[0], r.ok, console::format_reply(r));
  }

  void do_write() {
    writing_ = true;
    ws_.text(true);
    ws_.async_write(
        asio::buffer(*queue_.front()),
        [self = shared_from_this()](error_code ec, std::size_t) { self->on_write(ec); });
  }

  void on_write(error_code ec) {
    writing_ = false;
    if (ec) {
      closing_ = true;
      return;
    }
    bump(s_.n.frames_sent);
    queue_.pop_front();
    if (!queue_.empty() && !closing_) do_write();
  }

  DeskServer::Impl& s_;
  websocket::stream<beast::tcp_stream> ws_;
  http::request<http::empty_body> request_;
  beast::flat_buffer in_;
  std::deque<Message> queue_;
  bool writing_ = false;
  bool closing_ = false;
  bool accepted_ = false;
};

void start_ws_session(DeskServer::Impl& server, tcp::socket socket,
                      http::request<http::empty_body> request) {
  std::make_shared<WsSession>(server, std::move(socket))->run(std::move(request));
}

// ---- the server ------------------------------------------------------------------------

void DeskServer::Impl::do_accept() {
  acceptor.async_accept([this](error_code ec, tcp::socket socket) {
    if (ec == asio::error::operation_aborted) return;
    if (ec) {  // out of descriptors, say: try again shortly rather than spin
      accept_retry.expires_after(std::chrono::milliseconds(50));
      accept_retry.async_wait([this](error_code e) {
        if (!e) do_accept();
      });
      return;
    }
    on_accepted(std::move(socket));
    do_accept();
  });
}

void DeskServer::Impl::on_accepted(tcp::socket socket) {
  bump(n.total);
  if (n.open.load() >= cfg.max_connections) return refuse_busy(socket);
  error_code ec;
  socket.set_option(asio::socket_base::send_buffer_size(cfg.socket_send_buffer), ec);
  socket.set_option(tcp::no_delay(true), ec);
  start_http_session(*this, std::move(socket));
}

void DeskServer::Impl::refuse_busy(tcp::socket& socket) {
  // Answered and closed at once, without a session: a flood costs no memory that stays.
  bump(n.refused_busy);
  const std::string body = "desk: too many connections (limit " +
                           std::to_string(cfg.max_connections) + "); try again later\n";
  const std::string text =
      "HTTP/1.1 503 Service Unavailable\r\nContent-Type: text/plain\r\n"
      "Connection: close\r\nContent-Length: " +
      std::to_string(body.size()) + "\r\n\r\n" + body;
  error_code ec;
  socket.non_blocking(true, ec);
  (void)socket.write_some(asio::buffer(text), ec);  // a fresh socket's buffer takes it whole
  socket.shutdown(tcp::socket::shutdown_both, ec);
  socket.close(ec);
}

void DeskServer::Impl::schedule_tick() {
  // On an absolute schedule: the stream's rate does not sag by the time each tick takes.
  const auto now = std::chrono::steady_clock::now();
  const auto next = tick.expiry() + cfg.tick;
  tick.expires_at(next > now ? next : now + cfg.tick);
  tick.async_wait([this](error_code ec) {
    if (!ec) on_tick();
  });
}

void DeskServer::Impl::on_tick() {
  for (;;) {
    const std::size_t got = feed.take_buckets(scratch);
    if (got == 0) break;
    const std::span<const WrenchBucket> buckets(scratch.data(), got);
    keep_history(buckets);
    broadcast(std::make_shared<const std::string>(wrench_message(buckets)));
    if (got < scratch.size()) break;
  }
  for (auto& m : feed.take_messages()) broadcast(std::make_shared<const std::string>(std::move(m)));
  const auto now = std::chrono::steady_clock::now();
  if (now >= next_status && hooks.status) {
    last_status = std::make_shared<const std::string>(hooks.status());
    broadcast(last_status);
    next_status = now + cfg.status_every;
  }
  schedule_tick();
}

void DeskServer::Impl::broadcast(const Message& m) {
  std::erase_if(clients, [](const std::weak_ptr<WsSession>& c) { return c.expired(); });
  for (const auto& c : clients) {
    if (auto client = c.lock()) client->send(m);
  }
}

void DeskServer::Impl::keep_history(std::span<const WrenchBucket> buckets) {
  for (const auto& b : buckets) {
    history[history_next] = b;
    history_next = (history_next + 1) % history.size();
    history_count = std::min(history_count + 1, history.size());
  }
}

std::string DeskServer::Impl::history_message() const {
  std::vector<WrenchBucket> ordered;
  ordered.reserve(history_count);
  const std::size_t first = (history_next + history.size() - history_count) % history.size();
  for (std::size_t i = 0; i < history_count; ++i)
    ordered.push_back(history[(first + i) % history.size()]);
  return wrench_message(ordered);
}

void DeskServer::Impl::add_client(const std::shared_ptr<WsSession>& client) {
  clients.push_back(client);
  client->send(std::make_shared<const std::string>(hello_message(cfg.limits)));
  if (history_count > 0) client->send(std::make_shared<const std::string>(history_message()));
  for (auto& m : feed.history()) client->send(std::make_shared<const std::string>(std::move(m)));
  if (last_status) client->send(last_status);
}

DeskServer::DeskServer(DeskServerConfig config, DeskFeed& feed, DeskAssets assets, DeskHooks hooks)
    : impl_(std::make_unique<Impl>(std::move(config), feed, std::move(assets), std::move(hooks))) {}

DeskServer::~DeskServer() { stop(); }

void DeskServer::start() {
  Impl& s = *impl_;
  const auto& e = s.cfg.endpoint;
  error_code ec;
  const auto address = asio::ip::make_address(e.address, ec);
  const tcp::endpoint endpoint(address, e.port);
  if (!ec) s.acceptor.open(endpoint.protocol(), ec);
  if (!ec) s.acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) s.acceptor.bind(endpoint, ec);
  if (!ec) s.acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    throw DeskError("desk: cannot listen on " + e.address + ":" + std::to_string(e.port) + ": " +
                    ec.message());
  }
  s.port.store(s.acceptor.local_endpoint().port());
  s.do_accept();
  s.schedule_tick();
  s.thread = std::thread([&s] {
    pthread_setname_np(pthread_self(), "rac-desk");
    for (;;) {
      try {
        s.io.run();
        return;
      } catch (const std::exception& ex) {  // a bug in one session must not end the desk
        spdlog::error("desk: {}", ex.what());
      }
    }
  });
}

void DeskServer::stop() {
  Impl& s = *impl_;
  if (!s.thread.joinable()) return;
  s.io.stop();
  s.thread.join();
}

std::uint16_t DeskServer::port() const noexcept { return impl_->port.load(); }

DeskStats DeskServer::stats() const noexcept {
  const Counters& c = impl_->n;
  DeskStats s;
  s.connections_open = c.open.load();
  s.connections_total = c.total.load();
  s.refused_busy = c.refused_busy.load();
  s.bad_requests = c.bad_requests.load();
  s.too_large = c.too_large.load();
  s.not_found = c.not_found.load();
  s.traversal = c.traversal.load();
  s.timeouts = c.timeouts.load();
  s.ws_clients = c.ws_clients.load();
  s.ws_dropped_slow = c.ws_dropped.load();
  s.ws_bad_frames = c.ws_bad_frames.load();
  s.frames_sent = c.frames_sent.load();
  s.commands_run = c.commands_run.load();
  s.commands_refused = c.commands_refused.load();
  return s;
}

}  // namespace rac::cell::desk
