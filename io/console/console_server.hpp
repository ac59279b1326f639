#pragma once
// The operator console server: serves the line protocol (line_protocol.hpp) to several clients
// at once over a Unix domain socket and, when configured, a loopback-only TCP port that
// requires a token.
//
// Threads: start() spawns one server thread (plain, non-real-time, named "rac-console") that
// runs a Boost.Asio io_context: it accepts clients, reads their lines, runs the command
// handlers and writes replies. Nothing the server does ever waits for a client: every write is
// asynchronous, and each client has a bounded output queue (ServerConfig::max_output_bytes); a
// client that stops reading until its queue would overflow is disconnected with a log line. A
// slow or dead client therefore never blocks the other clients, the handlers or the
// controller's threads. The real-time loops never call into the server.
//
// Built-in commands (not registrable): help [command], subscribe [topic...],
// unsubscribe [topic...], auth <token> (TCP), quit (closes this connection after "OK bye").
// Events: publish_event() from any non-RT thread sends "EVENT <topic> <text>" to every client
// subscribed to that topic ("subscribe" with no topic subscribes to all).
//
// Unix socket: the parent directory is created (mode 0770 when the server creates it), the
// socket gets mode 0660 before it listens, an existing socket file is removed only when nobody
// accepts connections on it (stale, from a crashed daemon); a live one or a non-socket file at
// the path makes start() fail. stop() removes the socket file if it is still the one we made.
//
// Allocation: the server allocates freely on its own thread. Not for RT threads.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "io/console/command_registry.hpp"
#include "io/console/socket_path.hpp"
#include "rt/core/clock.hpp"

namespace rac::console {

/// Loopback TCP listener; off unless ServerConfig::tcp is set.
struct TcpListenerConfig {
  std::string address = "127.0.0.1";  ///< must be a loopback address (127.0.0.0/8 or ::1)
  std::uint16_t port = 0;             ///< 0 picks a free port (see ConsoleServer::tcp_port())
  std::string token;                  ///< >= kMinTokenBytes printable, no blanks; required
  /// A TCP client that has not authenticated this long after connecting [ns] is told
  /// "ERR unauthorised" and closed, so silent connections cannot hold client slots. > 0.
  rt::Nanos auth_timeout = 10 * rt::kNanosPerSecond;
  /// TCP connections waiting for their auth line at once; one more is told "ERR busy" and
  /// closed. They have their own limit, so they never take a local operator's slot. >= 1.
  std::size_t max_unauthenticated = 4;
  /// Authenticated TCP clients served at once (their own limit, beside max_clients). >= 1.
  std::size_t max_clients = 4;
};

inline constexpr std::size_t kMinTokenBytes = 16;
/// Longest reply or event line sent [bytes]; longer handler text is cut and marked.
inline constexpr std::size_t kMaxReplyBytes = std::size_t{16} * 1024;

struct ServerConfig {
  std::filesystem::path socket_path = default_socket_path();
  std::optional<TcpListenerConfig> tcp;
  std::string name = "rac";  ///< shown in the banner
  /// Local operator clients (Unix socket) served at once. A client over its kind's limit
  /// (this, or TcpListenerConfig::max_clients) is not simply refused: it gets the reserved
  /// path below.
  std::size_t max_clients = 16;
  /// The reserved path, so stop and e-stop always get through: a client over its kind's limit
  /// is greeted with a banner ending "busy: only <emergency commands>" and may send only the
  /// registry's emergency commands (CommandSpec::emergency) and quit, for emergency_timeout.
  /// At most max_emergency such connections at once; when they are all taken, the oldest one
  /// that has sent nothing is closed to make room, so connections that only sit there cannot
  /// starve it (one that floods connections still competes). >= 1.
  std::size_t max_emergency = 8;
  rt::Nanos emergency_timeout = 5 * rt::kNanosPerSecond;  ///< > 0
  /// A served client that sends no line this long [ns] is told "ERR not-allowed idle ..." and
  /// closed, so silent connections cannot hold operator slots for ever. A client with a
  /// subscription is exempt: it is waiting for events (e.g. rac-console --wait). > 0.
  rt::Nanos idle_timeout = 15 * 60 * rt::kNanosPerSecond;
  /// Bytes queued for one client that it has not read yet [bytes]; >= 2 * kMaxReplyBytes.
  std::size_t max_output_bytes = std::size_t{256} * 1024;
  /// A handler that runs longer than this [ns] (measured on rt::real_clock()) is logged with
  /// its command's name: it held up every client, and its work belongs in a JobRunner.
  rt::Nanos handler_budget = 10 * rt::kNanosPerMilli;
  /// Called on the server thread when a client's connection closes (EOF, quit, error, a
  /// refusal, shutdown), after its last reply: the commands' per-client state (control) is
  /// released here. Empty: nothing.
  std::function<void(ClientId)> on_disconnect;
  /// Log sink for connects, disconnects, dropped clients and stale sockets (server thread and
  /// start()/stop() caller). Empty: spdlog's default logger.
  std::function<void(std::string_view)> log;
};

class ConsoleServer {
 public:
  /// Takes the finished registry; nothing is opened yet.
  /// @throw ConsoleError when a config value is invalid (names the field and the reason).
  ConsoleServer(ServerConfig config, CommandRegistry registry);
  ConsoleServer(const ConsoleServer&) = delete;
  ConsoleServer& operator=(const ConsoleServer&) = delete;
  /// Calls stop().
  ~ConsoleServer();

  /// Open the listeners and start the server thread. Call once.
  /// @throw ConsoleError: socket path too long or unusable, another server listening on it, a
  ///        non-socket file in the way, a non-loopback TCP address, a missing or short token,
  ///        bind/listen failures (with strerror). Nothing stays open when it throws.
  void start();

  /// Close every connection and listener, join the thread, remove our socket file. Idempotent;
  /// any thread but the server's own (i.e. not from a handler).
  void stop() noexcept;

  /// Queue "EVENT <topic> <text>" for every client subscribed to `topic`. Any non-RT thread,
  /// including handlers. Never blocks; a no-op when the server is not running. Allocates.
  void publish_event(std::string_view topic, std::string_view text);

  /// The TCP port actually bound (after start(); 0 when TCP is off).
  [[nodiscard]] std::uint16_t tcp_port() const noexcept;
  /// Clients connected now (any thread; a snapshot).
  [[nodiscard]] std::size_t client_count() const noexcept;
  [[nodiscard]] const std::filesystem::path& socket_path() const noexcept;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rac::console
