#pragma once
// Inside the desk server (desk_server.cpp, desk_http_session.cpp only; not installed, not
// included by anything else): the state the server and its sessions share on the desk thread,
// and how a session is started. With Boost.Beast, which desk_server.hpp names none of.
// clang-format off
#include <utility>  // first: Boost 1.74's asio/awaitable.hpp uses std::exchange without it
// clang-format on
#include <algorithm>
#include <array>
#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cstdint>
#include <memory>
#include <span>
#include <string>
#include <thread>
#include <vector>

#include "rt/cell/desk/desk_server.hpp"

namespace rac::cell::desk {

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

inline void bump(std::atomic<std::uint64_t>& c) { c.fetch_add(1, std::memory_order_relaxed); }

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

/// Serves one accepted connection's HTTP requests (desk_http_session.cpp); an upgrade to /ws
/// becomes a WebSocket session. Desk thread.
void start_http_session(DeskServer::Impl& server, tcp::socket socket);
/// Accepts the WebSocket upgrade `request` on `socket` and streams to it (desk_server.cpp).
void start_ws_session(DeskServer::Impl& server, tcp::socket socket,
                      http::request<http::empty_body> request);

}  // namespace rac::cell::desk
