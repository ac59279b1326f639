#pragma once
// The supervisor terminal: VAL II monitor commands over the second serial line (9600 baud).
//
// Line protocol (what VAL II's terminal does, as far as the cell needs it):
//   host -> VAL   "<command>\r"
//   VAL  -> host  "<command echoed>\r\n" "<reply line>\r\n" ... "."      ('.' = the prompt)
// A reply line starting with '*' is a VAL error message ("*Unknown command*"); the command
// failed. The prompt is a '.' at the start of a line with nothing after it.
//
// Thread rule: one non-real-time thread (it allocates strings and blocks in poll()).
#include <sys/types.h>

#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "io/val/serial_line.hpp"
#include "rt/core/clock.hpp"

namespace rac::val {

struct SupervisorReply {
  bool ok = true;                  // false: VAL answered with an error line
  std::vector<std::string> lines;  // reply lines without the echo, CR/LF and prompt
  std::string error;               // the first '*' line when !ok
  /// The lines joined with '\n'.
  [[nodiscard]] std::string text() const;
};

/// The process at the other end of the line (the simulated cell), asked when a reply is late
/// by the timeout or the line breaks: the process, never a timer, tells "slow" from "gone".
struct SupervisorPeer {
  pid_t pid = -1;
  std::string name;  ///< names it in errors, e.g. "the simulated cell (cellsim, pid 123)"
  /// The simulated clock: a reply slow in real time (the simulator descheduled or stopped) is
  /// waited for as long as the process lives. The real clock keeps the timeout.
  bool wait_while_alive = false;
  /// Told once per command, when the timeout passed and the live peer is waited for.
  std::function<void(const std::string&)> on_wait;
};

class SupervisorTerminal {
 public:
  /// Takes over an open line (see SerialLine::open, 9600 baud by default).
  explicit SupervisorTerminal(SerialLine line, rt::Nanos default_timeout = 2 * rt::kNanosPerSecond);

  /// Sends one command and reads the reply up to the prompt.
  /// @param command   a VAL II monitor command without the CR, e.g. "SPEED 3"
  /// @param timeout   [ns] for the whole reply; <= 0 uses the default
  /// @return the reply; ok=false when VAL reported an error
  /// @throw PeerGoneError naming the peer's process and its end (exit status or signal) when
  ///        the line broke or the reply is late because the peer's process is gone (set_peer);
  ///        SupervisorError on a timeout (naming the command and what arrived; never while a
  ///        peer waited for while alive lives), on a broken line, or for a command with CR/LF
  SupervisorReply execute(std::string_view command, rt::Nanos timeout = 0);

  /// Names the process at the other end and whether a slow reply is waited for while it lives.
  void set_peer(SupervisorPeer peer) { peer_ = std::move(peer); }

  [[nodiscard]] SerialLine& line() noexcept { return line_; }

 private:
  void drain_unsolicited() noexcept;
  /// Whether to go on waiting for the reply to `command` after `waited` (throws when gone).
  bool keep_waiting(std::string_view command, rt::Nanos waited, bool told);
  /// Throws PeerGoneError when the peer's process ended (after a line break: it may be dying).
  void throw_if_peer_gone(std::string_view command, bool line_broke) const;
  SerialLine line_;
  rt::Nanos default_timeout_;
  SupervisorPeer peer_;
};

}  // namespace rac::val
