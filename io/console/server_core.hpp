#pragma once
// Private to the console server: the state shared by the server and its sessions. Every member
// is touched only on the server thread (inside io's handlers), except client_count (atomic) and
// io itself (post() is thread-safe).
#include <atomic>
#include <boost/asio/io_context.hpp>
#include <cstdint>
#include <map>
#include <memory>
#include <string_view>

#include "io/console/command_registry.hpp"
#include "io/console/console_server.hpp"

namespace rac::console {

class Session;
enum class Admission : std::uint8_t;

struct ServerCore {
  ServerCore(ServerConfig config_in, CommandRegistry registry_in)
      : config(std::move(config_in)), registry(std::move(registry_in)) {}

  void log(std::string_view line) const;
  void add(const std::shared_ptr<Session>& session);
  void remove(ClientId id);
  void close_all();
  /// Open sessions of this kind (remote: TCP) standing as `admission`.
  [[nodiscard]] std::size_t count(bool remote, Admission admission) const;
  /// Make room for one more reserved-path connection: true when there is room, after closing
  /// the oldest silent one if every place was taken; false when all are in use.
  [[nodiscard]] bool make_emergency_room();
  /// Deliver an already formatted event line to every subscriber of `topic`.
  void broadcast(const std::string& topic, const std::string& line);

  boost::asio::io_context io;
  const ServerConfig config;
  const CommandRegistry registry;
  std::map<ClientId, std::shared_ptr<Session>> sessions;
  ClientId next_id = 1;
  std::atomic<std::size_t> client_count{0};
};

/// The reply to "help" (no args: every command, "; "-separated) or "help <command...>".
[[nodiscard]] Reply help_reply(const CommandRegistry& registry, std::span<const std::string> args);

}  // namespace rac::console
