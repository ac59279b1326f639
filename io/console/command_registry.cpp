#include "io/console/command_registry.hpp"

#include <charconv>
#include <cmath>
#include <exception>
#include <utility>

#include "io/console/console_error.hpp"

namespace rac::console {
namespace {

constexpr std::array<std::string_view, 5> kReserved{"help", "subscribe", "unsubscribe", "auth",
                                                    "quit"};

bool is_command_word(std::string_view word) noexcept {
  if (word.empty()) return false;
  for (const char c : word) {
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '-' || c == '_')) return false;
  }
  return true;
}

// "kb load" -> {"kb", "load"}; "status" -> {"status", ""}.
std::pair<std::string_view, std::string_view> split_name(std::string_view name) noexcept {
  const auto space = name.find(' ');
  if (space == std::string_view::npos) return {name, {}};
  return {name.substr(0, space), name.substr(space + 1)};
}

// out += sep + item, with no separator before the first item.
void append_joined(std::string& out, std::string_view separator, std::string_view item) {
  if (!out.empty()) out += separator;
  out += item;
}

std::string format_limit(double value) {
  std::string text = std::to_string(value);
  while (text.size() > 1 && text.back() == '0') text.pop_back();
  if (!text.empty() && text.back() == '.') text.pop_back();
  return text;
}

void check_name(const CommandSpec& spec) {
  const auto [first, second] = split_name(spec.name);
  if (!is_command_word(first) || (!second.empty() && !is_command_word(second)) ||
      (spec.name.find(' ') != std::string::npos && second.empty())) {
    throw ConsoleError("console command name '" + spec.name +
                       "': must be one or two words of a-z, 0-9, '-' or '_'");
  }
  if (CommandRegistry::is_reserved(first)) {
    throw ConsoleError("console command name '" + spec.name + "': '" + std::string(first) +
                       "' is built into the server");
  }
}

void check_counts(const CommandSpec& spec) {
  if (spec.min_args > spec.max_args) {
    throw ConsoleError("console command '" + spec.name + "': min_args " +
                       std::to_string(spec.min_args) + " > max_args " +
                       std::to_string(spec.max_args));
  }
  if (spec.emergency && spec.name.find(' ') != std::string::npos) {
    throw ConsoleError("console command '" + spec.name + "': an emergency command is one word");
  }
  if (spec.args.empty() && spec.max_args > 0) {
    throw ConsoleError("console command '" + spec.name + "': takes arguments but names none");
  }
  if (spec.args.size() > spec.max_args) {
    throw ConsoleError("console command '" + spec.name + "': names more arguments than max_args");
  }
  if (spec.max_args + 2 > kMaxWords) {
    throw ConsoleError("console command '" + spec.name + "': max_args exceeds what one line holds");
  }
  if (!spec.handler) throw ConsoleError("console command '" + spec.name + "': no handler");
}

}  // namespace

Validator any_text() {
  return [](std::string_view) -> std::optional<std::string> { return std::nullopt; };
}

Validator non_empty() {
  return [](std::string_view text) -> std::optional<std::string> {
    if (text.empty()) return "must not be empty";
    return std::nullopt;
  };
}

Validator one_of(std::initializer_list<std::string_view> choices) {
  std::vector<std::string> options(choices.begin(), choices.end());
  std::string joined;
  for (const auto& option : options) append_joined(joined, "|", option);
  return [options = std::move(options),
          joined = std::move(joined)](std::string_view text) -> std::optional<std::string> {
    for (const auto& option : options) {
      if (option == text) return std::nullopt;
    }
    return "must be one of " + joined;
  };
}

std::optional<double> parse_number(std::string_view text) noexcept {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  double value = 0.0;
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value, std::chars_format::general);
  if (text.empty() || ec != std::errc{} || ptr != end || !std::isfinite(value)) return std::nullopt;
  return value;
}

std::optional<std::int64_t> parse_integer(std::string_view text) noexcept {
  if (!text.empty() && text.front() == '+') text.remove_prefix(1);
  std::int64_t value = 0;
  const auto* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, value);
  if (text.empty() || ec != std::errc{} || ptr != end) return std::nullopt;
  return value;
}

Validator number_in(double min, double max) {
  return [min, max](std::string_view text) -> std::optional<std::string> {
    const auto value = parse_number(text);
    if (!value) return "not a number";
    if (*value < min || *value > max) {
      return "out of range [" + format_limit(min) + ", " + format_limit(max) + "]";
    }
    return std::nullopt;
  };
}

Validator integer_in(std::int64_t min, std::int64_t max) {
  return [min, max](std::string_view text) -> std::optional<std::string> {
    const auto value = parse_integer(text);
    if (!value) return "not an integer";
    if (*value < min || *value > max) {
      return "out of range [" + std::to_string(min) + ", " + std::to_string(max) + "]";
    }
    return std::nullopt;
  };
}

bool CommandRegistry::is_reserved(std::string_view name) noexcept {
  for (const auto reserved : kReserved) {
    if (reserved == name) return true;
  }
  return false;
}

void CommandRegistry::add(CommandSpec spec) {
  check_name(spec);
  check_counts(spec);
  const auto [first, second] = split_name(spec.name);
  if (commands_.contains(spec.name)) {
    throw ConsoleError("console command '" + spec.name + "' registered twice");
  }
  if (second.empty() && is_group(first)) {
    throw ConsoleError("console command '" + spec.name + "' clashes with its subcommands");
  }
  if (!second.empty() && commands_.contains(first)) {
    throw ConsoleError("console command '" + spec.name + "' clashes with command '" +
                       std::string(first) + "'");
  }
  std::string name = spec.name;
  commands_.emplace(std::move(name), std::move(spec));
}

void CommandRegistry::add_simple(std::string name, std::string summary, Handler handler) {
  add(CommandSpec{.name = std::move(name),
                  .args = {},
                  .min_args = 0,
                  .max_args = 0,
                  .summary = std::move(summary),
                  .handler = std::move(handler)});
}

void CommandRegistry::add_emergency(std::string name, std::string summary, Handler handler) {
  add(CommandSpec{.name = std::move(name),
                  .args = {},
                  .min_args = 0,
                  .max_args = 0,
                  .summary = std::move(summary),
                  .handler = std::move(handler),
                  .emergency = true});
}

bool CommandRegistry::is_emergency(std::span<const std::string> words) const {
  if (words.empty()) return false;
  const CommandSpec* spec = find(words.front());
  return spec != nullptr && spec->emergency;
}

std::string CommandRegistry::emergency_names() const {
  std::string names;
  for (const auto& [name, spec] : commands_) {
    if (!spec.emergency) continue;
    if (!names.empty()) names += ' ';
    names += name;
  }
  return names;
}

const CommandSpec* CommandRegistry::find(std::string_view name) const {
  const auto it = commands_.find(name);
  return it == commands_.end() ? nullptr : &it->second;
}

bool CommandRegistry::is_group(std::string_view name) const {
  const std::string prefix = std::string(name) + " ";
  const auto it = commands_.lower_bound(prefix);
  return it != commands_.end() && it->first.starts_with(prefix);
}

std::vector<const CommandSpec*> CommandRegistry::commands() const {
  std::vector<const CommandSpec*> out;
  out.reserve(commands_.size());
  for (const auto& [name, spec] : commands_) out.push_back(&spec);
  return out;
}

std::string CommandRegistry::usage(const CommandSpec& spec) {
  std::string text = spec.name;
  for (std::size_t i = 0; i < spec.max_args; ++i) {
    const auto& arg = spec.args[std::min(i, spec.args.size() - 1)];
    std::string shown;
    for (const auto& c : arg.choices) shown += (shown.empty() ? "" : "|") + c;
    if (shown.empty()) shown = "<" + arg.name + ">";
    text += i < spec.min_args ? " " + shown : " [" + shown + "]";
  }
  return text;
}

ArgSpec choice(std::string name, std::initializer_list<std::string_view> choices) {
  ArgSpec arg(std::move(name), one_of(choices));
  for (const auto c : choices) arg.choices.emplace_back(c);
  return arg;
}

Reply CommandRegistry::check_args(const CommandSpec& spec,
                                  std::span<const std::string> args) const {
  if (args.size() < spec.min_args || args.size() > spec.max_args) {
    const std::string wanted =
        spec.min_args == spec.max_args
            ? std::to_string(spec.min_args)
            : std::to_string(spec.min_args) + ".." + std::to_string(spec.max_args);
    return Reply::error(ErrorCode::kBadArguments,
                        spec.name + " takes " + wanted + " argument(s), got " +
                            std::to_string(args.size()) + "; usage: " + usage(spec));
  }
  for (std::size_t i = 0; i < args.size(); ++i) {
    const auto& arg = spec.args[std::min(i, spec.args.size() - 1)];
    if (auto reason = arg.check(args[i])) {
      return Reply::error(ErrorCode::kBadArguments, spec.name + ": argument " +
                                                        std::to_string(i + 1) + " (" + arg.name +
                                                        ") '" + args[i] + "' " + *reason);
    }
  }
  return Reply::success();
}

Reply CommandRegistry::group_error(std::string_view group,
                                   std::span<const std::string> words) const {
  std::string subcommands;
  const std::string prefix = std::string(group) + " ";
  for (auto it = commands_.lower_bound(prefix);
       it != commands_.end() && it->first.starts_with(prefix); ++it) {
    append_joined(subcommands, "|", std::string_view(it->first).substr(prefix.size()));
  }
  if (words.size() < 2) {
    return Reply::error(ErrorCode::kBadArguments,
                        std::string(group) + " needs a subcommand: " + subcommands);
  }
  return Reply::error(ErrorCode::kBadArguments, std::string(group) + ": unknown subcommand '" +
                                                    words[1] + "' (" + subcommands + ")");
}

Reply CommandRegistry::dispatch(std::span<const std::string> words, ClientId client) const {
  if (words.empty()) return Reply::error(ErrorCode::kUnknownCommand, "empty command");
  const CommandSpec* spec = nullptr;
  std::size_t name_words = 1;
  if (is_group(words[0])) {
    if (words.size() >= 2) spec = find(words[0] + " " + words[1]);
    if (spec == nullptr) return group_error(words[0], words);
    name_words = 2;
  } else {
    spec = find(words[0]);
  }
  if (spec == nullptr) {
    return Reply::error(ErrorCode::kUnknownCommand,
                        "'" + words[0] + "' is not a command; 'help' lists them");
  }
  const auto args = words.subspan(name_words);
  if (auto bad = check_args(*spec, args); !bad.ok) return bad;
  try {
    return spec->handler(CommandCall{spec->name, args, client});
  } catch (const std::exception& e) {
    return Reply::error(ErrorCode::kFailed, spec->name + ": " + e.what());
  }
}

}  // namespace rac::console
