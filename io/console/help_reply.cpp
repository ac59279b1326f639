#include <span>

#include "io/console/server_core.hpp"

namespace rac::console {
namespace {

struct Builtin {
  std::string_view usage;
  std::string_view summary;
};

constexpr std::array<Builtin, 5> kBuiltins{{
    {"help [command]", "list the commands, or show one command's usage"},
    {"subscribe [topic...]", "receive EVENT lines for these topics (none given: all)"},
    {"unsubscribe [topic...]", "stop EVENT lines for these topics (none given: all)"},
    {"auth token", "authenticate a TCP connection (its first line)"},
    {"quit", "close this connection"},
}};

std::string entry(std::string_view usage, std::string_view summary) {
  return std::string(usage) + " -- " + std::string(summary);
}

std::string builtin_name(std::string_view usage) {
  return std::string(usage.substr(0, usage.find(' ')));
}

}  // namespace

Reply help_reply(const CommandRegistry& registry, std::span<const std::string> args) {
  std::string text;
  const auto append = [&text](const std::string& item) {
    if (!text.empty()) text += "; ";
    text += item;
  };
  if (args.empty()) {
    for (const auto* spec : registry.commands()) {
      append(entry(CommandRegistry::usage(*spec), spec->summary));
    }
    for (const auto& builtin : kBuiltins) append(entry(builtin.usage, builtin.summary));
    return Reply::success(text);
  }
  std::string name = args[0];
  for (std::size_t i = 1; i < args.size(); ++i) name += " " + args[i];
  for (const auto& builtin : kBuiltins) {
    if (builtin_name(builtin.usage) == name)
      return Reply::success(entry(builtin.usage, builtin.summary));
  }
  if (const auto* spec = registry.find(name)) {
    return Reply::success(entry(CommandRegistry::usage(*spec), spec->summary));
  }
  if (args.size() == 1 && registry.is_group(name)) {
    for (const auto* spec : registry.commands()) {
      if (spec->name.starts_with(name + " "))
        append(entry(CommandRegistry::usage(*spec), spec->summary));
    }
    return Reply::success(text);
  }
  return Reply::error(ErrorCode::kUnknownCommand,
                      "'" + name + "' is not a command; 'help' lists them");
}

}  // namespace rac::console
