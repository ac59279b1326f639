#pragma once
// The console's command table: what each command is called, which arguments it takes, its help
// text and its handler. The registry checks a command's arguments (count and per-argument
// validators) and refuses bad ones with "ERR bad-arguments <reason>" BEFORE the handler runs,
// so a handler only ever sees arguments that passed their checks.
//
// Commands may be one word ("status") or two words ("kb load"): a two-word name registers a
// subcommand of a group, and "kb" alone or "kb frob" get a bad-arguments reply listing the
// group's subcommands.
//
// Thread rules: register every command before the registry is handed to the ConsoleServer;
// after that it is only read (const), by the server's thread. Handlers run on the console
// server's thread, which is NOT real-time but serves every client: a handler must return
// within milliseconds (no waiting for an insertion, a file of unknown size, a network peer).
// Long work is started by the handler and reported later (see job_runner.hpp): the handler
// returns "OK started" and the work publishes "EVENT <topic> ..." lines when it ends.
// A handler that throws gets "ERR failed <what()>"; nothing else is affected.
//
// Allocation: registration and dispatch allocate (std::function, std::string). Not for RT use.
#include <cstddef>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "io/console/line_protocol.hpp"

namespace rac::console {

/// Checks one argument: nullopt when it is acceptable, else the reason it is not
/// (e.g. "not a number", "must be one of on|off|start|stop").
using Validator = std::function<std::optional<std::string>(std::string_view)>;

/// Any text, including empty.
[[nodiscard]] Validator any_text();
/// A non-empty word.
[[nodiscard]] Validator non_empty();
/// Exactly one of `choices` (case-sensitive).
[[nodiscard]] Validator one_of(std::initializer_list<std::string_view> choices);
/// A finite decimal number (e.g. "-2.5", "1e-3") within [min, max].
[[nodiscard]] Validator number_in(double min, double max);
/// A decimal integer within [min, max].
[[nodiscard]] Validator integer_in(std::int64_t min, std::int64_t max);

/// Parse helpers for handlers (the validators above guarantee these succeed).
[[nodiscard]] std::optional<double> parse_number(std::string_view text) noexcept;
[[nodiscard]] std::optional<std::int64_t> parse_integer(std::string_view text) noexcept;

/// A positional argument: its name (for usage and error messages) and its check. `choices`,
/// when given, are the only words it takes: usage shows them ("on|off") instead of the name,
/// and rac-console completes them.
struct ArgSpec {
  ArgSpec(std::string name_in, Validator check_in = any_text(),
          std::vector<std::string> choices_in = {})
      : name(std::move(name_in)), check(std::move(check_in)), choices(std::move(choices_in)) {}
  std::string name;
  Validator check;
  std::vector<std::string> choices;
};
/// An argument that is one of `choices` (its check is one_of(choices)).
[[nodiscard]] ArgSpec choice(std::string name, std::initializer_list<std::string_view> choices);

/// Identifies a connected client for the lifetime of its connection (never reused).
using ClientId = std::uint64_t;

/// What a handler receives.
struct CommandCall {
  std::string_view command;           ///< "status", "kb load", ...
  std::span<const std::string> args;  ///< validated arguments (after the command's words)
  ClientId client = 0;                ///< who sent it
};

using Handler = std::function<Reply(const CommandCall&)>;

struct CommandSpec {
  std::string name;           ///< one or two lower-case words: "status", "kb load"
  std::vector<ArgSpec> args;  ///< positional arguments; the last one repeats up to max_args
  std::size_t min_args = 0;
  std::size_t max_args = 0;  ///< must be >= min_args and, when args is empty, 0
  std::string summary;       ///< one line: what the command does
  Handler handler;
  /// Served on the reserved path too: a client over its kind's limit may still send it (stop,
  /// estop), so no number of other clients can keep it from the cell. One-word commands only.
  bool emergency = false;
};

class CommandRegistry {
 public:
  /// Add a command. @throw ConsoleError when the name is empty, not lower-case words, already
  /// registered, reserved (built into the server: help, subscribe, unsubscribe, auth, quit),
  /// clashes with a group ("kb" after "kb load" or vice versa), the arg counts are
  /// inconsistent, or there is no handler.
  void add(CommandSpec spec);

  /// Shorthand for a command with no arguments.
  void add_simple(std::string name, std::string summary, Handler handler);
  /// Shorthand for an emergency command with no arguments (CommandSpec::emergency).
  void add_emergency(std::string name, std::string summary, Handler handler);

  /// True when `words` (a tokenised line) names an emergency command.
  [[nodiscard]] bool is_emergency(std::span<const std::string> words) const;
  /// The emergency commands' names, " "-separated ("estop stop"), for the busy banner.
  [[nodiscard]] std::string emergency_names() const;

  /// Resolve `words` (a tokenised line) and run the command, or return the ERR reply that says
  /// why not (unknown-command, bad-arguments). Exceptions from the handler become ERR failed.
  [[nodiscard]] Reply dispatch(std::span<const std::string> words, ClientId client) const;

  /// "name <arg1> <arg2> [<arg3>]", choices as "a|b": e.g. "place <dx> <dy> <drz>",
  /// "learn on|off|start|stop", "wrench [lb|si]". The name is the words before the first '<',
  /// '[' or choice word (rac-console's completion reads it so).
  [[nodiscard]] static std::string usage(const CommandSpec& spec);

  /// Every command in name order (for help).
  [[nodiscard]] std::vector<const CommandSpec*> commands() const;
  [[nodiscard]] const CommandSpec* find(std::string_view name) const;
  /// True when `name` is the first word of some two-word command.
  [[nodiscard]] bool is_group(std::string_view name) const;

  /// Names the server implements itself; add() refuses them.
  [[nodiscard]] static bool is_reserved(std::string_view name) noexcept;

 private:
  [[nodiscard]] Reply check_args(const CommandSpec& spec, std::span<const std::string> args) const;
  [[nodiscard]] Reply group_error(std::string_view group, std::span<const std::string> words) const;

  std::map<std::string, CommandSpec, std::less<>> commands_;
};

}  // namespace rac::console
