// The only file of the daemon that includes Boost.Beast (it is heavy to compile).
#include "rt/cell/desk/desk_server.hpp"

#include <pthread.h>
#include <spdlog/spdlog.h>

#include <array>
#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <deque>
#include <optional>
#include <thread>
#include <vector>

namespace rac::cell::desk {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using error_code = boost::system::error_code;
using Message = std::shared_ptr<const std::string>;

struct Counters {
  std::atomic<std::uint64_t> open{0}, total{0}, refused_busy{0}, bad_requests{0}, too_large{0},
      not_found{0}, traversal{0}, timeouts{0}, ws_clients{0}, ws_dropped{0}, ws_bad_frames{0},
      frames_sent{0}, commands_run{0}, commands_refused{0};
};

void bump(std::atomic<std::uint64_t>& c) { c.fetch_add(1, std::memory_order_relaxed); }

// A path for an error message: printable, and short.
std::string shown(std::string_view path) {
  std::string out = console::sanitise(path.substr(0, 120));
  if (path.size() > 120) out += "...";
  return out;
}

// "..", a backslash, a NUL or an encoded dot/slash anywhere: a way out of www/ (or an attempt).
bool is_traversal(std::string_view path) {
  if (path.find("..") != std::string_view::npos || path.find('\\') != std::string_view::npos ||
      path.find('\0') != std::string_view::npos) {
    return true;
  }
  for (std::size_t i = path.find('%'); i != std::string_view::npos; i = path.find('%', i + 1)) {
    const std::string_view code = path.substr(i + 1, 2);
    if (code == "2e" || code == "2E" || code == "2f" || code == "2F" || code == "5c" ||
        code == "5C" || code == "00") {
      return true;
    }
  }
  return false;
}

}  // namespace

class WsSession;

struct DeskServer::Impl {
  Impl(DeskServerConfig c, DeskFeed& f, DeskAssets a, DeskHooks h)
      : cfg(std::move(c)),
        feed(f),
        assets(std::move(a)),
        hooks(std::move(h)),
        history(std::max<std::size_t>(
            1, static_cast<std::size_t>(cfg.limits.window_s * 1000.0 / cfg.limits.bucket_ms))),
        scratch(1024) {}

  void do_accept();
  void on_accepted(tcp::socket socket);
  void refuse_busy(tcp::socket& socket);
  void schedule_tick();
  void on_tick();
  void broadcast(const Message& m);
  void add_client(const std::shared_ptr<WsSession>& client);
  void keep_history(std::span<const WrenchBucket> buckets);
  [[nodiscard]] std::string history_message() const;

  // Declared before io: pending handlers (and the sessions they hold) are destroyed with io,
  // and a session's destructor counts itself out here.
  DeskServerConfig cfg;
  DeskFeed& feed;
  DeskAssets assets;
  DeskHooks hooks;
  Counters n;
  std::atomic<std::uint16_t> port{0};
  std::vector<std::weak_ptr<WsSession>> clients;  // desk thread
  std::vector<WrenchBucket> history;              // the last window_s of buckets, a ring
  std::size_t history_next = 0, history_count = 0;
  std::vector<WrenchBucket> scratch;
  Message last_status;
  std::chrono::steady_clock::time_point next_status{};

  asio::io_context io{1};
  tcp::acceptor acceptor{io};
  asio::steady_timer tick{io};
  asio::steady_timer accept_retry{io};
  std::thread thread;
};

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

// ---- HTTP ------------------------------------------------------------------------------

class HttpSession : public std::enable_shared_from_this<HttpSession> {
 public:
  HttpSession(DeskServer::Impl& s, tcp::socket socket)
      : s_(s), stream_(std::move(socket)), buffer_(s.cfg.max_request_bytes + 1024) {
    bump(s_.n.open);
  }
  HttpSession(const HttpSession&) = delete;
  HttpSession& operator=(const HttpSession&) = delete;
  ~HttpSession() { s_.n.open.fetch_sub(1); }

  void run() {
    parser_.emplace();
    parser_->header_limit(static_cast<std::uint32_t>(s_.cfg.max_request_bytes));
    stream_.expires_after(s_.cfg.io_timeout);
    http::async_read(
        stream_, buffer_, *parser_,
        [self = shared_from_this()](error_code ec, std::size_t) { self->on_read(ec); });
  }

 private:
  void on_read(error_code ec) {
    if (ec == http::error::end_of_stream) return close();
    if (ec == beast::error::timeout) {  // the stream closed itself: nothing to answer on
      bump(s_.n.timeouts);
      return;
    }
    if (ec == http::error::header_limit || ec == http::error::buffer_overflow) {
      bump(s_.n.too_large);
      return refuse(http::status::request_header_fields_too_large,
                    "desk: request too large (limit " + std::to_string(s_.cfg.max_request_bytes) +
                        " bytes of request line and headers)");
    }
    if (ec == http::error::unexpected_body || ec == http::error::body_limit) {
      bump(s_.n.too_large);
      return refuse(http::status::payload_too_large, "desk: requests carry no body (GET only)");
    }
    if (ec) {
      bump(s_.n.bad_requests);
      return refuse(http::status::bad_request, "desk: malformed HTTP request: " + ec.message());
    }
    handle(parser_->release());
  }

  void handle(http::request<http::empty_body> req) {
    const std::string_view target(req.target().data(), req.target().size());
    const std::string_view path = target.substr(0, target.find('?'));
    if (path.empty() || path[0] != '/') {
      bump(s_.n.bad_requests);
      return refuse(http::status::bad_request,
                    "desk: request target must be a path: " + shown(target));
    }
    if (is_traversal(path)) {
      bump(s_.n.traversal);
      return refuse(http::status::bad_request, "desk: path traversal refused: " + shown(path));
    }
    if (websocket::is_upgrade(req)) {
      if (path != "/ws") {
        bump(s_.n.not_found);
        return refuse(http::status::not_found, "desk: the stream is at /ws, not " + shown(path));
      }
      return upgrade(std::move(req));
    }
    if (req.method() != http::verb::get && req.method() != http::verb::head) {
      bump(s_.n.bad_requests);
      return refuse(http::status::method_not_allowed, "desk: only GET (the desk is a view)");
    }
    const Asset* asset = s_.assets.find(path);
    if (asset == nullptr) {
      bump(s_.n.not_found);
      return refuse(http::status::not_found, "desk: no such page: " + shown(path));
    }
    serve(*asset, req);
  }

  void upgrade(http::request<http::empty_body> req) {
    // A page from another site must not read the cell (browsers send Origin; tools need not).
    const auto o = req[http::field::origin];
    const auto h = req[http::field::host];
    const std::string origin(o.data(), o.size()), host(h.data(), h.size());
    if (!origin.empty() && origin != "http://" + host) {
      bump(s_.n.bad_requests);
      return refuse(http::status::forbidden,
                    "desk: WebSocket from another origin refused: " +
                        shown(std::string_view(origin.data(), origin.size())));
    }
    stream_.expires_never();  // the WebSocket keeps its own timeouts
    std::make_shared<WsSession>(s_, stream_.release_socket())->run(std::move(req));
  }

  void serve(const Asset& asset, const http::request<http::empty_body>& req) {
    file_.emplace(http::status::ok, req.version());
    file_->set(http::field::server, "rac-desk");
    file_->set(http::field::content_type, asset.content_type);
    file_->set(http::field::cache_control, "no-store");
    file_->set("X-Content-Type-Options", "nosniff");
    if (req.method() == http::verb::get) file_->body() = {asset.bytes.data(), asset.bytes.size()};
    file_->content_length(asset.bytes.size());
    file_->keep_alive(req.keep_alive());
    http::async_write(stream_, *file_, [self = shared_from_this()](error_code ec, std::size_t) {
      if (ec || !self->file_->keep_alive()) return self->close();
      self->run();
    });
  }

  void refuse(http::status status, std::string text) {
    error_.emplace(status, 11);
    error_->set(http::field::server, "rac-desk");
    error_->set(http::field::content_type, "text/plain; charset=utf-8");
    error_->body() = std::move(text) + "\n";
    error_->keep_alive(false);
    error_->prepare_payload();
    stream_.expires_after(s_.cfg.io_timeout);
    http::async_write(stream_, *error_,
                      [self = shared_from_this()](error_code, std::size_t) { self->linger(); });
  }

  // After a refusal the client may still be sending (the rest of an oversized request):
  // closing now would reset the connection and could destroy the refusal before it is read.
  // So stop sending, discard what still arrives for a short while, then close.
  void linger() {
    error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    stream_.expires_after(std::chrono::milliseconds(200));
    stream_.async_read_some(asio::buffer(discard_),
                            [self = shared_from_this()](error_code e, std::size_t) {
                              if (e) return self->stream_.close();
                              self->linger_more();
                            });
  }
  void linger_more() {
    stream_.async_read_some(asio::buffer(discard_),
                            [self = shared_from_this()](error_code e, std::size_t) {
                              if (e) return self->stream_.close();
                              self->linger_more();
                            });
  }

  void close() {
    error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_send, ec);
    stream_.close();
  }

  DeskServer::Impl& s_;
  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::empty_body>> parser_;
  std::optional<http::response<http::span_body<const char>>> file_;
  std::optional<http::response<http::string_body>> error_;
  std::array<char, 2048> discard_{};
};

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
  std::make_shared<HttpSession>(*this, std::move(socket))->run();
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
