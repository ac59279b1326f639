#include "io/console/client_connection.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstring>
#include <utility>

#include "io/console/console_error.hpp"
#include "io/console/line_protocol.hpp"
#include "io/console/socket_path.hpp"

namespace rac::console {

ClientConnection ClientConnection::connect_unix(const std::filesystem::path& path) {
  check_socket_path(path);
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw ConsoleError(with_errno("console client: socket()", errno));
  ClientConnection connection(fd);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  const std::string text = path.string();
  std::memcpy(address.sun_path, text.c_str(), text.size() + 1);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    throw ConsoleError(with_errno("cannot connect to console socket '" + text + "'", errno));
  }
  return connection;
}

ClientConnection ClientConnection::connect_tcp(const std::string& host, std::uint16_t port) {
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(port);
  if (::inet_pton(AF_INET, host.c_str(), &address.sin_addr) != 1) {
    throw ConsoleError("console client: '" + host + "' is not an IPv4 address");
  }
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw ConsoleError(with_errno("console client: socket()", errno));
  ClientConnection connection(fd);
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
    throw ConsoleError(
        with_errno("cannot connect to console at " + host + ":" + std::to_string(port), errno));
  }
  return connection;
}

ClientConnection::ClientConnection(ClientConnection&& other) noexcept
    : fd_(std::exchange(other.fd_, -1)), buffer_(std::move(other.buffer_)), eof_(other.eof_) {}

ClientConnection& ClientConnection::operator=(ClientConnection&& other) noexcept {
  if (this != &other) {
    if (fd_ >= 0) ::close(fd_);
    fd_ = std::exchange(other.fd_, -1);
    buffer_ = std::move(other.buffer_);
    eof_ = other.eof_;
  }
  return *this;
}

ClientConnection::~ClientConnection() {
  if (fd_ >= 0) ::close(fd_);
}

bool ClientConnection::send_raw(std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
    if (n < 0) {
      if (errno == EINTR) continue;
      return false;
    }
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

bool ClientConnection::send_line(std::string_view line) {
  std::string framed(line);
  framed.push_back('\n');
  return send_raw(framed);
}

bool ClientConnection::fill(bool blocking) {
  if (eof_) return false;
  std::array<char, 4096> chunk{};
  for (;;) {
    const ssize_t n = ::recv(fd_, chunk.data(), chunk.size(), blocking ? 0 : MSG_DONTWAIT);
    if (n > 0) {
      buffer_.append(chunk.data(), static_cast<std::size_t>(n));
      return true;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && !blocking && (errno == EAGAIN || errno == EWOULDBLOCK)) return true;
    eof_ = true;
    return false;
  }
}

std::optional<std::string> ClientConnection::pop_line() {
  const auto end = buffer_.find('\n');
  if (end == std::string::npos) {
    if (buffer_.size() < kMaxServerLineBytes) return std::nullopt;
    std::string cut = buffer_.substr(0, kMaxServerLineBytes);
    buffer_.erase(0, kMaxServerLineBytes);
    return cut;
  }
  std::string line = buffer_.substr(0, end);
  buffer_.erase(0, end + 1);
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

std::optional<std::string> ClientConnection::read_line() {
  for (;;) {
    if (auto line = pop_line()) return line;
    if (!fill(true)) return std::nullopt;
  }
}

std::optional<std::string> ClientConnection::read_reply() {
  std::string reply;
  for (;;) {
    auto line = read_line();
    if (!line) return line;
    const auto kind = classify_server_line(*line);
    if (kind == ServerLineKind::kEvent) continue;
    reply += *line;
    if (kind != ServerLineKind::kContinuation) return reply;
    reply += '\n';
  }
}

bool ClientConnection::read_available() { return fill(false); }

void ClientConnection::shutdown_send() noexcept { ::shutdown(fd_, SHUT_WR); }

}  // namespace rac::console
