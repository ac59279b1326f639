// The desk's HTTP side: one connection's requests, refused clearly when bad, the page's static
// files served, an upgrade to /ws handed to a WebSocket session.
#include <optional>

#include "rt/cell/desk/desk_server_impl.hpp"

namespace rac::cell::desk {
namespace {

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
    start_ws_session(s_, stream_.release_socket(), std::move(req));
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

}  // namespace

void start_http_session(DeskServer::Impl& server, tcp::socket socket) {
  std::make_shared<HttpSession>(server, std::move(socket))->run();
}

}  // namespace rac::cell::desk
