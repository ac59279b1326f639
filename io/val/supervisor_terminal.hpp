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

class SupervisorTerminal {
 public:
  /// Takes over an open line (see SerialLine::open, 9600 baud by default).
  explicit SupervisorTerminal(SerialLine line, rt::Nanos default_timeout = 2 * rt::kNanosPerSecond);

  /// Sends one command and reads the reply up to the prompt.
  /// @param command   a VAL II monitor command without the CR, e.g. "SPEED 3"
  /// @param timeout   [ns] for the whole reply; <= 0 uses the default
  /// @return the reply; ok=false when VAL reported an error
  /// @throw SupervisorError on a timeout (naming the command and what arrived), on a broken
  ///        line, or for a command containing CR/LF
  SupervisorReply execute(std::string_view command, rt::Nanos timeout = 0);

  [[nodiscard]] SerialLine& line() noexcept { return line_; }

 private:
  void drain_unsolicited() noexcept;
  SerialLine line_;
  rt::Nanos default_timeout_;
};

}  // namespace rac::val
