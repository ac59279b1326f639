#pragma once
// The desk's server: one page (the static files of DeskAssets) and one WebSocket stream
// (/ws) on its own non-RT thread, with Boost.Beast. Beast stays inside desk_server.cpp and
// desk_http_session.cpp (through desk_server_impl.hpp): this header names none of it.
//
// Every 10 ms (tick) the desk thread takes what the DeskFeed gathered — decimated wrench
// buckets, events, steps, campaign rows — and sends it to every browser; every 250 ms it adds
// a status message (hooks.status). Each browser has a bounded send queue: one that falls
// max_queued_messages behind (it stopped reading, its link is too slow) is dropped, never
// waited for; nothing it does can hold up the feed, the drain thread or the cell.
//
// Bad input gets a clear refusal and costs nothing that stays: malformed HTTP (400), a request
// over max_request_bytes (431) or with a body (413), a method other than GET (405), a path
// with "..", a backslash or an encoded dot (400, path traversal), an unknown path (404), a
// WebSocket frame over max_frame_bytes (closed, 1009 "too big"), more than max_connections at
// once (503, closed at once), a client that never completes its request (closed after
// io_timeout).
//
// Threads: construct, start(), stop() from one thread; stats() and port() from any thread.
#include <chrono>
#include <cstdint>
#include <functional>
#include <memory>
#include <span>
#include <string>

#include "io/console/line_protocol.hpp"
#include "rt/cell/desk/desk_assets.hpp"
#include "rt/cell/desk/desk_endpoint.hpp"
#include "rt/cell/desk/desk_feed.hpp"
#include "rt/cell/desk/desk_protocol.hpp"

namespace rac::cell::desk {

struct DeskServerConfig {
  DeskEndpoint endpoint;
  std::string token;  // "" = none: the page can only stop and e-stop
  DeskLimits limits;
  std::size_t max_connections = 32;       // HTTP and WebSocket together
  std::size_t max_request_bytes = 8192;   // request line and headers
  std::size_t max_frame_bytes = 4096;     // a WebSocket message from the page
  std::size_t max_queued_messages = 128;  // per browser: > 1 s of frames at the 10 ms tick
  int socket_send_buffer = 64 * 1024;     // per connection, so a stalled reader shows soon
  std::chrono::milliseconds io_timeout{10000};
  std::chrono::milliseconds tick{10};  // 100 messages a second at most, each its buckets
  std::chrono::milliseconds status_every{250};
};

struct DeskHooks {
  /// The status message (desk_status.hpp); desk thread, every status_every.
  std::function<std::string()> status;
  /// Runs a command that refuse_desk_command() let through: the console's registry (desk
  /// thread; the registry's handlers return at once).
  std::function<console::Reply(std::span<const std::string>)> command;
};

/// What the server has seen (any thread).
struct DeskStats {
  std::uint64_t connections_open = 0, connections_total = 0, refused_busy = 0;
  std::uint64_t bad_requests = 0, too_large = 0, not_found = 0, traversal = 0, timeouts = 0;
  std::uint64_t ws_clients = 0, ws_dropped_slow = 0, ws_bad_frames = 0, frames_sent = 0;
  std::uint64_t commands_run = 0, commands_refused = 0;
};

class DeskServer {
 public:
  DeskServer(DeskServerConfig config, DeskFeed& feed, DeskAssets assets, DeskHooks hooks);
  DeskServer(const DeskServer&) = delete;
  DeskServer& operator=(const DeskServer&) = delete;
  ~DeskServer();

  /// Binds and starts the desk thread. @throw DeskError when the address cannot be bound.
  void start();
  void stop();
  /// The bound port (the kernel's choice for port 0); 0 before start().
  [[nodiscard]] std::uint16_t port() const noexcept;
  [[nodiscard]] DeskStats stats() const noexcept;

  struct Impl;  // desk_server_impl.hpp: the server and its sessions only

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace rac::cell::desk
