#include "tests/cell/desk/desk_client.hpp"

// clang-format off
#include <utility>  // before Boost 1.74's asio: its awaitable.hpp uses std::exchange
// clang-format on
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/core/detail/base64.hpp>
#include <boost/beast/websocket.hpp>
#include <stdexcept>

namespace rac::test::desk {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;

struct WsClient::Impl {
  asio::io_context io;
  websocket::stream<tcp::socket> ws{io};
  beast::flat_buffer buffer;
  bool pending = false, done = false, closed = false;
  boost::system::error_code read_error;
};

WsClient::WsClient(const std::string& host, std::uint16_t port, const std::string& path,
                   std::optional<int> receive_buffer)
    : impl_(std::make_unique<Impl>()) {
  auto& s = impl_->ws.next_layer();
  const tcp::endpoint endpoint(asio::ip::make_address(host), port);
  s.open(endpoint.protocol());
  if (receive_buffer) s.set_option(asio::socket_base::receive_buffer_size(*receive_buffer));
  boost::system::error_code ec;
  s.connect(endpoint, ec);
  if (ec)
    throw std::runtime_error("connect " + host + ":" + std::to_string(port) + ": " + ec.message());
  impl_->ws.handshake(host + ":" + std::to_string(port), path, ec);
  if (ec) throw std::runtime_error("WebSocket handshake " + path + ": " + ec.message());
}

WsClient::~WsClient() {
  boost::system::error_code ec;
  impl_->ws.next_layer().close(ec);
}

std::optional<std::string> WsClient::read(std::chrono::milliseconds timeout) {
  Impl& c = *impl_;
  if (c.closed) return std::nullopt;
  if (!c.pending) {
    c.pending = true;
    c.done = false;
    c.ws.async_read(c.buffer, [&c](boost::system::error_code ec, std::size_t) {
      c.done = true;
      c.read_error = ec;
    });
  }
  c.io.restart();
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (!c.done && std::chrono::steady_clock::now() < until) {
    c.io.run_for(until - std::chrono::steady_clock::now());
    if (c.io.stopped()) c.io.restart();
  }
  if (!c.done) return std::nullopt;
  c.pending = false;
  if (c.read_error) {
    c.closed = true;
    return std::nullopt;
  }
  std::string text = beast::buffers_to_string(c.buffer.data());
  c.buffer.consume(c.buffer.size());
  return text;
}

void WsClient::send(const std::string& text) {
  boost::system::error_code ec;
  impl_->ws.text(true);
  impl_->ws.write(asio::buffer(text), ec);
  if (ec) throw std::runtime_error("WebSocket write: " + ec.message());
}

bool WsClient::closed() const { return impl_->closed; }
int WsClient::close_code() const { return static_cast<int>(impl_->ws.reason().code); }

std::string http_exchange(std::uint16_t port, const std::string& request,
                          std::chrono::milliseconds timeout) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) throw std::runtime_error("socket failed");
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    throw std::runtime_error("connect to port " + std::to_string(port) + " failed");
  }
  std::size_t sent = 0;
  while (sent < request.size()) {
    const auto n = ::send(fd, request.data() + sent, request.size() - sent, MSG_NOSIGNAL);
    if (n <= 0) break;  // the server may refuse before reading it all
    sent += static_cast<std::size_t>(n);
  }
  std::string out;
  const auto until = std::chrono::steady_clock::now() + timeout;
  char buf[4096];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        until - std::chrono::steady_clock::now());
    if (left.count() <= 0) break;
    pollfd p{fd, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) break;
    const auto n = ::recv(fd, buf, sizeof buf, 0);
    if (n <= 0) break;
    out.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fd);
  return out;
}

std::string http_get(std::uint16_t port, const std::string& path) {
  return http_exchange(port,
                       "GET " + path + " HTTP/1.1\r\nHost: 127.0.0.1\r\nConnection: close\r\n\r\n");
}

int status_of(const std::string& response) {
  if (response.rfind("HTTP/1.", 0) != 0 || response.size() < 12) return 0;
  return std::atoi(response.substr(9, 3).c_str());
}

std::string body_of(const std::string& response) {
  const auto at = response.find("\r\n\r\n");
  return at == std::string::npos ? "" : response.substr(at + 4);
}

std::string base64_decode(const std::string& text) {
  std::string out(beast::detail::base64::decoded_size(text.size()), '\0');
  const auto [written, read] = beast::detail::base64::decode(out.data(), text.data(), text.size());
  (void)read;
  out.resize(written);
  return out;
}

}  // namespace rac::test::desk
