// libFuzzer target: arbitrary bytes from a client, through the server's own line path (framer
// -> byte check -> ignorable -> tokenise -> registry dispatch with validators). Checks that
// nothing crashes, that every answered line gets exactly one well-formed reply line, and that
// handlers only ever see arguments that passed their validators.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>
#include <string_view>

#include "io/console/command_registry.hpp"
#include "io/console/line_framer.hpp"
#include "io/console/line_protocol.hpp"

namespace {

using namespace rac::console;

void require(bool condition) {
  if (!condition) std::abort();
}

const CommandRegistry& registry() {
  static const CommandRegistry commands = [] {
    CommandRegistry r;
    r.add_simple("status", "state", [](const CommandCall&) { return Reply::success("idle"); });
    r.add({.name = "place",
           .args = {{"dx", number_in(-50, 50)},
                    {"dy", number_in(-50, 50)},
                    {"drz", number_in(-180, 180)}},
           .min_args = 3,
           .max_args = 3,
           .summary = "reposition",
           .handler = [](const CommandCall& call) {
             for (const auto& arg : call.args) {
               const auto value = parse_number(arg);
               require(value.has_value() && *value >= -180 && *value <= 180);
             }
             return Reply::success("placed");
           }});
    r.add({.name = "learn",
           .args = {{"state", one_of({"on", "off", "start", "stop"})}},
           .min_args = 1,
           .max_args = 1,
           .summary = "learning",
           .handler = [](const CommandCall& call) { return Reply::success(call.args[0]); }});
    r.add({.name = "kb load",
           .args = {{"FILE", non_empty()}},
           .min_args = 1,
           .max_args = 1,
           .summary = "load",
           .handler = [](const CommandCall& call) {
             require(!call.args[0].empty());
             return Reply::success(call.args[0]);  // may hold anything: must come out sanitised
           }});
    r.add({.name = "set",
           .args = {{"param", one_of({"vigilance", "settle_ms"})}, {"value", integer_in(0, 1000)}},
           .min_args = 2,
           .max_args = 2,
           .summary = "set",
           .handler = [](const CommandCall&) { return Reply::success(); }});
    return r;
  }();
  return commands;
}

// One well-formed reply line: OK[ text] or ERR <known code> <message>, printable, no newline.
void check_reply_line(const std::string& line) {
  for (const char c : line) require(is_allowed_byte(static_cast<unsigned char>(c)) && c != '\t');
  const auto kind = classify_server_line(line);
  require(kind == ServerLineKind::kOk || kind == ServerLineKind::kErr);
  if (kind == ServerLineKind::kErr) {
    const auto code_end = line.find(' ', 4);
    require(parse_error_code(std::string_view(line).substr(4, code_end - 4)).has_value());
  }
}

bool answer(const FramedLine& line) {
  // expects_reply() judges a line as the client sends it; the framer has dropped one '\r'.
  const std::string as_sent = std::string(line.text) + "\r";
  std::optional<Reply> reply;
  if (line.too_long) {
    require(line.text.empty() && line.length > kMaxLineBytes);
    reply = Reply::error(ErrorCode::kLineTooLong, "too long");
  } else if (auto bad = check_line_bytes(line.text)) {
    require(expects_reply(as_sent));
    reply = bad;
  } else if (!is_ignorable(line.text)) {
    require(expects_reply(as_sent));
    const Tokens tokens = tokenise(line.text);
    require(tokens.ok() || tokens.words.empty());
    require(tokens.words.size() <= kMaxWords);
    reply = tokens.ok() ? registry().dispatch(tokens.words, 1)
                        : Reply::error(ErrorCode::kBadArguments, tokens.error);
    // A quoted word always tokenises back to itself.
    for (const auto& word : tokens.words) {
      const Tokens again = tokenise("x " + quote_word(word));
      require(again.ok() && again.words.size() == 2 && again.words[1] == word);
    }
  } else {
    require(!expects_reply(as_sent));
  }
  if (reply) check_reply_line(format_reply(*reply));
  return true;
}

}  // namespace

// NOLINTNEXTLINE(readability-identifier-naming): the name libFuzzer calls
extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  LineFramer framer;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  // Feed in two uneven chunks so chunk boundaries inside lines are exercised too.
  const std::size_t cut = size == 0 ? 0 : data[0] % (size + 1);
  framer.feed(bytes.substr(0, cut), answer);
  framer.feed(bytes.substr(cut), answer);
  framer.feed("\n", answer);  // end the last line
  return 0;
}
