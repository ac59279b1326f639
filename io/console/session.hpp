#pragma once
// Private to the console server: one connected client. Owns the socket, the line framer, the
// bounded output queue and the client's subscriptions. All methods run on the server thread.
//
// Admission (per kind of client: local Unix, remote TCP): a TCP connection first waits for its
// auth line (its own limit, TcpListenerConfig::max_unauthenticated); an authenticated client is
// served while its kind is under its limit, else it gets the reserved path (only emergency
// commands, for ServerConfig::emergency_timeout). Served clients that stay silent and subscribe
// to nothing are closed after ServerConfig::idle_timeout.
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

/// Where a connection stands against its kind's limit.
enum class Admission : std::uint8_t {
  kPending,    ///< not admitted yet (a TCP client before its auth line)
  kServed,     ///< a full client: counts toward its kind's limit
  kEmergency,  ///< over the limit: the reserved path, emergency commands only
};

class Session : public std::enable_shared_from_this<Session> {
 public:
  Session(ServerCore& core, ClientId id, std::string peer, bool needs_auth);
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  virtual ~Session() = default;

  /// Admit the client (see above), send its banner (or the ERR busy line and close), read.
  void start();
  /// Queue one line ('\n' appended). Disconnects the client when its queue would overflow.
  /// Dropped once the session is closing (after quit or a refusal).
  void deliver(std::string_view line);
  /// Close now; `why` goes to the log.
  void close(std::string_view why);
  [[nodiscard]] bool wants(const std::string& topic) const;
  [[nodiscard]] ClientId id() const noexcept { return id_; }
  /// True while open and standing as `admission` among clients of this kind (remote: TCP).
  [[nodiscard]] bool counts_as(bool remote, Admission admission) const noexcept;
  /// An open reserved-path connection that has sent no line yet.
  [[nodiscard]] bool is_silent_emergency() const noexcept;
  /// Close it with "ERR busy <why>" after flushing.
  void refuse(std::string_view why);

 protected:
  virtual void async_read(char* data, std::size_t size) = 0;
  virtual void async_write_front(const std::string& line) = 0;
  virtual void close_socket() noexcept = 0;
  /// Call on_timer() after `timeout` (replacing any earlier one) unless the socket is closed.
  virtual void arm_timer(rt::Nanos timeout) = 0;
  void on_timer(const boost::system::error_code& ec);
  void on_read(const boost::system::error_code& ec, std::size_t bytes);
  void on_written(const boost::system::error_code& ec);

 private:
  void read_more();
  bool on_line(const FramedLine& line);
  [[nodiscard]] std::optional<Reply> answer(const FramedLine& line);
  [[nodiscard]] std::optional<Reply> answer_unauthenticated(const std::vector<std::string>& words);
  [[nodiscard]] std::optional<Reply> answer_emergency(const std::vector<std::string>& words);
  /// Serve the client or put it on the reserved path. @return the banner's busy note ("" when
  /// served), or nullopt when it was refused (and is closing).
  [[nodiscard]] std::optional<std::string> admit();
  void on_idle_check();
  /// help, subscribe, unsubscribe, auth, quit (the registry's reserved names).
  [[nodiscard]] std::optional<Reply> answer_builtin(const std::vector<std::string>& words);
  /// Run a registry command, logging it when it overran ServerConfig::handler_budget.
  [[nodiscard]] Reply timed_dispatch(const std::vector<std::string>& words);
  Reply subscribe(std::span<const std::string> topics, bool on);
  void close_after_flush();

  ServerCore& core_;
  const ClientId id_;
  const std::string peer_;
  const bool remote_;  // TCP: its own limits
  bool authenticated_;
  Admission admission_ = Admission::kPending;
  bool sent_line_ = false;
  rt::Nanos last_line_ = 0;  // rt::real_clock(), at admission or the last line received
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
