#pragma once
// A blocking client end of the console protocol, over a Unix domain socket or loopback TCP.
// Used by rac-console and by tests. Sends lines as given (no checks: the server judges them,
// so tests can send garbage) and reads '\n'-terminated lines.
//
// Thread rules: one thread at a time per connection. Blocking calls (connect, read_line,
// send) wait on the socket; not for real-time threads. Allocates.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace rac::console {

class ClientConnection {
 public:
  /// @throw ConsoleError naming the path and strerror (ENOENT: no server, ECONNREFUSED: stale).
  static ClientConnection connect_unix(const std::filesystem::path& path);
  /// @throw ConsoleError naming host:port and the reason.
  static ClientConnection connect_tcp(const std::string& host, std::uint16_t port);

  ClientConnection(ClientConnection&& other) noexcept;
  ClientConnection& operator=(ClientConnection&& other) noexcept;
  ClientConnection(const ClientConnection&) = delete;
  ClientConnection& operator=(const ClientConnection&) = delete;
  ~ClientConnection();

  /// Send `line` followed by '\n'. @return false when the server has gone (EPIPE etc.).
  [[nodiscard]] bool send_line(std::string_view line);
  /// Send bytes exactly as given. @return false when the server has gone.
  [[nodiscard]] bool send_raw(std::string_view bytes);

  /// Next line without its '\n' (and '\r'); blocks. nullopt at end of stream or error.
  /// Lines longer than kMaxServerLineBytes are cut there.
  [[nodiscard]] std::optional<std::string> read_line();
  /// The next reply (events are skipped): its line, or, for a multi-line reply, its "OK- "
  /// continuation lines and its final line joined with '\n'; nullopt at end of stream.
  [[nodiscard]] std::optional<std::string> read_reply();

  /// Read whatever the socket has now without blocking (for poll loops). @return false at end
  /// of stream or error.
  [[nodiscard]] bool read_available();
  /// A complete line already received, if any (never blocks).
  [[nodiscard]] std::optional<std::string> pop_line();

  /// The socket, for poll(); valid while the connection lives.
  [[nodiscard]] int fd() const noexcept { return fd_; }
  /// Half-close: tell the server we send nothing more.
  void shutdown_send() noexcept;

  static constexpr std::size_t kMaxServerLineBytes = 1 << 20;

 private:
  explicit ClientConnection(int fd) noexcept : fd_(fd) {}
  bool fill(bool blocking);

  int fd_ = -1;
  std::string buffer_;
  bool eof_ = false;
};

}  // namespace rac::console
