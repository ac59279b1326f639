#pragma once
// Private to the console server: one connected client. Owns the socket, the line framer, the
// bounded output queue and the client's subscriptions. All methods run on the server thread.
//
// Life cycle: accepted -> start() sends the banner and reads; lines are answered in order;
// close() (EOF, error, quit, queue overflow, server stop) closes the socket, which cancels the
// pending read and write, and removes the session from the core. Handlers keep the object alive
// through shared_from_this until they have run.
#include <array>
#include <cstddef>
#include <deque>
#include <memory>
#include <optional>
#include <set>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/console/line_framer.hpp"
#include "io/console/server_core.hpp"
#include "rt/core/clock.hpp"

namespace rac::console {

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(ServerCore& core, ClientId id, std::string peer, bool needs_auth);
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  virtual ~Session() = default;

  /// Send the banner (or, when `refusal` is set, that ERR line and close) and start reading.
  void start(const std::optional<Reply>& refusal = std::nullopt);
  /// Queue one line ('\n' appended). Disconnects the client when its queue would overflow.
  /// Dropped once the session is closing (after quit or a refusal).
  void deliver(std::string_view line);
  /// Close now; `why` goes to the log.
  void close(std::string_view why);
  [[nodiscard]] bool wants(const std::string& topic) const;
  [[nodiscard]] ClientId id() const noexcept { return id_; }

 protected:
  virtual void async_read(char* data, std::size_t size) = 0;
  virtual void async_write_front(const std::string& line) = 0;
  virtual void close_socket() noexcept = 0;
  /// Call on_auth_deadline() after `timeout` unless the socket is closed first.
  virtual void start_auth_timer(rt::Nanos timeout) = 0;
  void on_auth_deadline(const boost::system::error_code& ec);
  void on_read(const boost::system::error_code& ec, std::size_t bytes);
  void on_written(const boost::system::error_code& ec);

 private:
  void read_more();
  bool on_line(const FramedLine& line);
  [[nodiscard]] std::optional<Reply> answer(const FramedLine& line);
  [[nodiscard]] std::optional<Reply> answer_unauthenticated(const std::vector<std::string>& words);
  /// help, subscribe, unsubscribe, auth, quit (the registry's reserved names).
  [[nodiscard]] std::optional<Reply> answer_builtin(const std::vector<std::string>& words);
  /// Run a registry command, logging it when it overran ServerConfig::handler_budget.
  [[nodiscard]] Reply timed_dispatch(const std::vector<std::string>& words);
  Reply subscribe(std::span<const std::string> topics, bool on);
  void close_after_flush();

  ServerCore& core_;
  const ClientId id_;
  const std::string peer_;
  bool authenticated_;
  LineFramer framer_;
  std::array<char, 4096> read_buffer_{};
  std::deque<std::string> output_;  // front() is being written when writing_
  std::size_t output_bytes_ = 0;
  bool writing_ = false;
  bool closing_ = false;  // no more reading; close once output_ is empty
  bool closed_ = false;
  bool all_topics_ = false;
  std::set<std::string, std::less<>> topics_;
};

/// Make a session over an accepted socket (Unix or TCP).
template <class Socket>
std::shared_ptr<Session> make_session(ServerCore& core, Socket socket, std::string peer,
                                      bool needs_auth);

}  // namespace rac::console
