#pragma once
// The operator console's line protocol (version 1). Transport-independent: the server, the
// rac-console client, the tests and the fuzzer all use these functions, so the rules below hold
// in one place.
//
// Framing
//  - The server sends a banner line on connect: "RAC <name> console protocol 1 ...". A TCP
//    connection's banner ends in "auth required": the first line must then be "auth <token>".
//  - One command per line, terminated by '\n'; a '\r' just before the '\n' is dropped (telnet,
//    `nc -C`). A line holds at most kMaxLineBytes bytes, not counting the terminator.
//  - Every command line gets exactly one reply line:  "OK[ <text>]"  or  "ERR <code> <message>".
//    An OK reply may be preceded by continuation lines "OK- <text>" (help, kb show): a client
//    reads lines until the first that is not "OK-" (nor an EVENT), and that line ends the reply.
//    ERR replies are always one line. A client that ignores continuation lines still finds
//    the reply's status in its last line; single-line replies are unchanged.
//  - Lines that are empty, only blanks, or whose first non-blank character is '#' (a comment, so
//    command files can be piped) are ignored and get no reply.
//  - The server may send "EVENT <topic> <text>" lines at any time to clients that subscribed;
//    a client tells them from replies by the first word. Events never replace a reply.
//  - Reply and event text is one line of printable ASCII: the server replaces any control or
//    non-ASCII byte a handler produced with '?', so a reply can never split into two lines.
//
// Bytes: a command line may hold printable ASCII (0x20..0x7E) and TAB only. Anything else (NUL,
// other control bytes, DEL, bytes >= 0x80, e.g. binary garbage or UTF-8) is refused as
// "ERR bad-bytes" naming the first offending byte and its offset; nothing runs.
//
// Tokenising (a small subset of the POSIX shell's rules):
//  - words are separated by runs of blanks (space, TAB);
//  - '...' quotes literally (no escapes inside);
//  - "..." quotes with two escapes: \" and \\ (any other backslash is kept as is);
//  - outside quotes, a backslash escapes the next character;
//  - quoted and unquoted parts join into one word: a"b c"d is the word `ab cd`; "" is an
//    empty word;
//  - an unterminated quote or a trailing lone backslash is an error (bad-arguments);
//  - at most kMaxWords words per line (bad-arguments beyond).
//  Command names are case-sensitive (all lower case).
//
// Error codes (the fixed set; the wire spelling is the second word of an ERR line):
//   unknown-command  the first word names no command
//   bad-arguments    wrong number of arguments, an argument failed its check, bad quoting
//   line-too-long    more than kMaxLineBytes bytes before '\n'
//   bad-bytes        a byte outside printable ASCII and TAB
//   busy             the command cannot start now (another long job runs, too many clients)
//   not-allowed      the command is known but refused in the present state
//   unauthorised     TCP client that has not sent a valid "auth <token>" line
//   failed           the command ran and failed (the message says why)
//
// Thread rules: every function here is pure (no shared state) and may be called from any
// non-real-time thread. They allocate (std::string, std::vector); never call them on a
// real-time thread. None throws except std::bad_alloc.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rac::console {

inline constexpr int kProtocolVersion = 1;
/// Longest command line [bytes], terminator excluded. 256 is what the issue asks for and is
/// plenty for "place dx dy drz" or "kb load <path>".
inline constexpr std::size_t kMaxLineBytes = 256;
/// Most words in one command line (a command plus its arguments).
inline constexpr std::size_t kMaxWords = 16;

enum class ErrorCode : std::uint8_t {
  kUnknownCommand = 1,
  kBadArguments = 2,
  kLineTooLong = 3,
  kBadBytes = 4,
  kBusy = 5,
  kNotAllowed = 6,
  kUnauthorised = 7,
  kFailed = 8,
};

/// Wire spelling: "unknown-command", "bad-arguments", ...
[[nodiscard]] std::string_view wire_name(ErrorCode code) noexcept;
/// Inverse of wire_name(); nullopt for anything not in the set.
[[nodiscard]] std::optional<ErrorCode> parse_error_code(std::string_view name) noexcept;

/// A handler's answer: OK with optional text, or an error code with a message.
struct Reply {
  bool ok = true;
  ErrorCode code = ErrorCode::kFailed;  ///< meaningful only when !ok
  std::string text;                     ///< OK text or error message; one line (sanitised)
  std::vector<std::string> lines;       ///< OK only: continuation lines sent before `text`

  /// An OK reply of several lines: `lines` as "OK- ..." lines, then "OK <last>".
  [[nodiscard]] static Reply multiline(std::vector<std::string> lines, std::string last) {
    Reply r{true, ErrorCode::kFailed, std::move(last), {}};
    r.lines = std::move(lines);
    return r;
  }

  [[nodiscard]] static Reply success(std::string text = {}) {
    return {true, ErrorCode::kFailed, std::move(text), {}};
  }
  [[nodiscard]] static Reply error(ErrorCode code, std::string message) {
    return {false, code, std::move(message), {}};
  }
};

/// "OK <text>" / "OK" / "ERR <code> <message>", without the '\n'. Text is sanitised. The final
/// line only: see format_reply_lines() for a multi-line reply.
[[nodiscard]] std::string format_reply(const Reply& reply);
/// Every line of the reply, in sending order: "OK- <line>" for each continuation line (OK
/// replies only), then format_reply(reply).
[[nodiscard]] std::vector<std::string> format_reply_lines(const Reply& reply);
/// "EVENT <topic> <text>" (or "EVENT <topic>"), without the '\n'. Topic and text sanitised;
/// blanks in the topic become '-' so the topic stays one word.
[[nodiscard]] std::string format_event(std::string_view topic, std::string_view text);
/// The banner line, without the '\n'.
[[nodiscard]] std::string format_banner(std::string_view server_name, bool auth_required);

/// Replace every byte outside printable ASCII (including '\r' and '\n') with '?'.
[[nodiscard]] std::string sanitise(std::string_view text);

/// Printable ASCII or TAB.
[[nodiscard]] constexpr bool is_allowed_byte(unsigned char byte) noexcept {
  return byte == '\t' || (byte >= 0x20 && byte <= 0x7E);
}

/// nullopt when every byte of `line` is allowed; else the ERR reply naming the first bad byte.
[[nodiscard]] std::optional<Reply> check_line_bytes(std::string_view line);

/// Empty, only blanks, or a '#' comment: such a line is ignored and gets no reply.
[[nodiscard]] bool is_ignorable(std::string_view line) noexcept;

/// Whether the server answers this line (a line as sent, without its '\n'; a trailing '\r' is
/// ignored): false only for lines is_ignorable() accepts and that pass the length and byte
/// checks. Clients use it to know whether to wait for a reply.
[[nodiscard]] bool expects_reply(std::string_view line);

/// The words of a line, or the reason the line does not tokenise.
struct Tokens {
  std::vector<std::string> words;
  std::string error;  ///< empty on success
  [[nodiscard]] bool ok() const noexcept { return error.empty(); }
};
/// Split a line (already checked by check_line_bytes) into words by the rules above.
[[nodiscard]] Tokens tokenise(std::string_view line);

/// Quote a word so tokenise() returns it unchanged (used by clients building command lines).
[[nodiscard]] std::string quote_word(std::string_view word);

/// What a line received from a server is, judged by its first word.
/// kContinuation: "OK- <text>", a line of a multi-line reply that more lines follow.
enum class ServerLineKind : std::uint8_t { kOk, kErr, kEvent, kBanner, kContinuation, kOther };
[[nodiscard]] ServerLineKind classify_server_line(std::string_view line) noexcept;

}  // namespace rac::console
