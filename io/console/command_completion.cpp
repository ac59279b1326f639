#include "io/console/command_completion.hpp"

#include <algorithm>
#include <set>
#include <sstream>

namespace rac::console {
namespace {

std::vector<std::string> split_words(std::string_view text) {
  std::vector<std::string> words;
  std::istringstream in{std::string(text)};
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// "[lb|si]" -> {"lb", "si"}; "[--force]" -> {"--force"}; "<file>" -> {} (free text);
// "<on|off>" (a placeholder named after its choices) -> {"on", "off"}.
std::vector<std::string> choices_of(std::string word) {
  if (word.starts_with("[")) word = word.substr(1);
  if (word.ends_with("]")) word.pop_back();
  if (word.starts_with("<")) {
    word = word.substr(1);
    if (word.ends_with("...")) word.resize(word.size() - 3);
    if (word.ends_with(">")) word.pop_back();
    if (word.find('|') == std::string::npos) return {};
  }
  std::vector<std::string> out;
  std::istringstream in(word);
  for (std::string c; std::getline(in, c, '|');) {
    if (!c.empty()) out.push_back(c);
  }
  return out;
}

bool is_argument(const std::string& word) {
  return word.starts_with("<") || word.starts_with("[") || word.find('|') != std::string::npos;
}

std::vector<std::string> matching(const std::vector<std::string>& candidates,
                                  std::string_view prefix) {
  std::set<std::string> out;
  for (const auto& c : candidates) {
    if (c.starts_with(prefix)) out.insert(c);
  }
  return {out.begin(), out.end()};
}

}  // namespace

void CommandCompletion::load_help(std::string_view reply) {
  commands_.clear();
  std::istringstream in{std::string(reply)};
  for (std::string line; std::getline(in, line);) {
    if (!line.starts_with("OK- ")) continue;
    const std::string body = line.substr(4);
    const auto gap = body.find("  ");
    if (gap == std::string::npos || gap == 0) continue;  // not a usage line
    const auto words = split_words(std::string_view(body).substr(0, gap));
    Command command;
    for (const auto& w : words) {
      if (command.choices.empty() && !is_argument(w) && command.name.size() < 2) {
        command.name.push_back(w);
      } else {
        command.choices.push_back(choices_of(w));
      }
    }
    if (command.name.empty()) continue;
    command.names_commands = command.name.front() == "help";
    commands_.push_back(std::move(command));
  }
}

std::vector<std::string> CommandCompletion::first_words() const {
  std::vector<std::string> out;
  for (const auto& c : commands_) out.push_back(c.name.front());
  return out;
}

std::vector<std::string> CommandCompletion::complete(const std::vector<std::string>& words,
                                                     std::string_view prefix) const {
  if (words.empty()) return matching(first_words(), prefix);
  // The longest command name the words start with: "kb save" before "kb".
  const Command* best = nullptr;
  std::vector<std::string> second;  // subcommands when words is just a group name
  for (const auto& c : commands_) {
    if (c.name.front() != words.front()) continue;
    if (c.name.size() == 2) {
      if (words.size() == 1) second.push_back(c.name[1]);
      if (words.size() >= 2 && words[1] == c.name[1]) best = &c;
    } else if (best == nullptr) {
      best = &c;
    }
  }
  if (!second.empty()) return matching(second, prefix);
  if (best == nullptr) return {};
  if (best->names_commands) return matching(first_words(), prefix);
  const std::size_t arg = words.size() - best->name.size();
  if (best->choices.empty()) return {};
  // The last argument repeats (CommandSpec::args).
  return matching(best->choices[std::min(arg, best->choices.size() - 1)], prefix);
}

}  // namespace rac::console
