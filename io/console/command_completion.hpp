#pragma once
// rac-console's Tab completion: command names, then the words an argument takes where the
// server says (choices such as "on|off|start|stop"). The table comes from the server's own
// `help` reply (line_protocol.hpp, multi-line), whose lines start with each command's usage
// (CommandRegistry::usage(): "kb save <file> [--force]", "learn on|off|start|stop"), so the
// client completes exactly the commands this server has, without a list of its own.
//
// Pure (no I/O, no libedit); one thread. Allocates.
#include <string>
#include <string_view>
#include <vector>

namespace rac::console {

class CommandCompletion {
 public:
  /// Reads the reply to `help` as ClientConnection::read_reply() returns it ("OK- " lines and
  /// the final line, '\n'-separated). Lines that are not "OK- <usage>  <summary>" are skipped.
  void load_help(std::string_view help_reply);

  /// The completions of `prefix`, the word being typed, after `words` (the complete words
  /// before it on the line). Sorted, without duplicates; empty when nothing is known.
  [[nodiscard]] std::vector<std::string> complete(const std::vector<std::string>& words,
                                                  std::string_view prefix) const;

  [[nodiscard]] std::size_t size() const noexcept { return commands_.size(); }

 private:
  struct Command {
    std::vector<std::string> name;                  // one or two words
    std::vector<std::vector<std::string>> choices;  // per argument; empty: free text
    bool names_commands = false;                    // help [<command>]: completes command names
  };
  [[nodiscard]] std::vector<std::string> first_words() const;
  std::vector<Command> commands_;
};

}  // namespace rac::console
