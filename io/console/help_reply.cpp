#include <algorithm>
#include <span>

#include "io/console/server_core.hpp"

namespace rac::console {
namespace {

// `help` is the one reply an operator reads as a page, so it is a multi-line reply
// (line_protocol.hpp): one command per line, usage in a column, then its summary.
struct Builtin {
  std::string_view usage;
  std::string_view summary;
};

constexpr std::array<Builtin, 5> kBuiltins{{
    {"help [<command>]", "list the commands, or show one command's usage"},
    {"subscribe [<topic>...]", "receive EVENT lines for these topics (none given: all)"},
    {"unsubscribe [<topic>...]", "stop EVENT lines for these topics (none given: all)"},
    {"auth <token>", "authenticate a TCP connection (its first line)"},
    {"quit", "close this connection"},
}};

constexpr std::size_t kUsageColumn = 34;  // wider usages push their summary right

std::string entry(std::string_view usage, std::string_view summary) {
  std::string line(usage);
  line.append(line.size() < kUsageColumn ? kUsageColumn - line.size() : 2, ' ');
  return line + std::string(summary);
}

std::string builtin_name(std::string_view usage) {
  return std::string(usage.substr(0, usage.find(' ')));
}

Reply one_command(std::string_view usage, std::string_view summary, bool emergency) {
  std::vector<std::string> lines{"usage: " + std::string(usage), "  " + std::string(summary)};
  if (emergency) lines.emplace_back("  served to every client, even on the reserved path");
  return Reply::multiline(std::move(lines), std::string(usage) + " -- " + std::string(summary));
}

}  // namespace

Reply help_reply(const CommandRegistry& registry, std::span<const std::string> args) {
  std::vector<std::string> lines;
  if (args.empty()) {
    for (const auto* spec : registry.commands()) {
      lines.push_back(entry(CommandRegistry::usage(*spec), spec->summary));
    }
    for (const auto& builtin : kBuiltins) lines.push_back(entry(builtin.usage, builtin.summary));
    const std::size_t count = lines.size();
    return Reply::multiline(std::move(lines),
                            std::to_string(count) + " commands; 'help <command>' shows one");
  }
  std::string name = args[0];
  for (std::size_t i = 1; i < args.size(); ++i) name += " " + args[i];
  for (const auto& builtin : kBuiltins) {
    if (builtin_name(builtin.usage) == name)
      return one_command(builtin.usage, builtin.summary, false);
  }
  if (const auto* spec = registry.find(name)) {
    return one_command(CommandRegistry::usage(*spec), spec->summary, spec->emergency);
  }
  if (args.size() == 1 && registry.is_group(name)) {
    for (const auto* spec : registry.commands()) {
      if (spec->name.starts_with(name + " "))
        lines.push_back(entry(CommandRegistry::usage(*spec), spec->summary));
    }
    const std::size_t count = lines.size();
    return Reply::multiline(std::move(lines), name + ": " + std::to_string(count) + " commands");
  }
  return Reply::error(ErrorCode::kUnknownCommand,
                      "'" + name + "' is not a command; 'help' lists them");
}

}  // namespace rac::console
