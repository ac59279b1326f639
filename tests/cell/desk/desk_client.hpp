#pragma once
// Test clients for the desk: a Boost.Beast WebSocket client with timeouts (Beast stays in
// desk_client.cpp), and raw HTTP over a plain socket for the bad-input cases.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>

namespace rac::test::desk {

class WsClient {
 public:
  /// Connects and does the WebSocket handshake on ws://host:port/path. `receive_buffer` (bytes)
  /// sets SO_RCVBUF before connecting (a small one makes a client that never reads stall the
  /// server soon). @throw std::runtime_error when the connection or the handshake fails.
  WsClient(const std::string& host, std::uint16_t port, const std::string& path,
           std::optional<int> receive_buffer = std::nullopt);
  WsClient(const WsClient&) = delete;
  WsClient& operator=(const WsClient&) = delete;
  ~WsClient();

  /// The next message, or nullopt on timeout (the read stays pending for the next call) or
  /// when the server closed the connection (closed() then tells).
  std::optional<std::string> read(std::chrono::milliseconds timeout);
  /// @throw std::runtime_error when the write fails.
  void send(const std::string& text);
  [[nodiscard]] bool closed() const;
  /// The close code the server sent (1009 "too big", ...), 0 when none.
  [[nodiscard]] int close_code() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Sends `request` bytes to 127.0.0.1:port and returns everything the server sends until it
/// closes the connection or `timeout` passes. @throw std::runtime_error when it cannot connect.
std::string http_exchange(std::uint16_t port, const std::string& request,
                          std::chrono::milliseconds timeout = std::chrono::milliseconds(5000));
/// A plain GET of `path` (Connection: close).
std::string http_get(std::uint16_t port, const std::string& path);
/// The status code of an HTTP response text ("HTTP/1.1 404 ..." → 404), 0 when not one.
int status_of(const std::string& response);
/// The body of an HTTP response text.
std::string body_of(const std::string& response);
/// Base64 (DevTools screenshots) to bytes.
std::string base64_decode(const std::string& text);

}  // namespace rac::test::desk
