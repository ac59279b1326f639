#include "io/console/rac_console/pipe_mode.hpp"

#include <iostream>

#include "io/console/line_protocol.hpp"

namespace rac::console::tool {
namespace {

// The topic of an "EVENT <topic> ..." line.
std::string event_topic(const std::string& line) {
  const auto start = line.find(' ') + 1;
  return line.substr(start, line.find(' ', start) - start);
}

bool is_quit(const std::string& line) {
  const Tokens tokens = tokenise(line);
  return tokens.ok() && tokens.words.size() == 1 && tokens.words[0] == "quit";
}

}  // namespace

int run_pipe_mode(ClientConnection& connection, std::istream& input, std::ostream& output,
                  const PipeOptions& options) {
  if (!options.wait_topic.empty()) {
    const auto reply = connection.send_line("subscribe " + quote_word(options.wait_topic))
                           ? connection.read_reply()
                           : std::nullopt;
    if (!reply || classify_server_line(*reply) != ServerLineKind::kOk) {
      std::cerr << "rac-console: cannot subscribe to '" << options.wait_topic
                << "': " << reply.value_or("(closed)") << '\n';
      return kConnectionLost;
    }
  }
  bool all_ok = true;
  bool waited_event_seen = false;
  const auto is_waited_event = [&options](const std::string& line) {
    return !options.wait_topic.empty() && classify_server_line(line) == ServerLineKind::kEvent &&
           event_topic(line) == options.wait_topic;
  };
  std::string command;
  while (std::getline(input, command)) {
    if (!expects_reply(command)) continue;
    if (!connection.send_line(command)) {
      std::cerr << "rac-console: the server closed the connection\n";
      return kConnectionLost;
    }
    for (;;) {
      const auto line = connection.read_line();
      if (!line) {
        std::cerr << "rac-console: the server closed the connection before replying to '"
                  << sanitise(command) << "'\n";
        return kConnectionLost;
      }
      output << *line << '\n' << std::flush;
      const auto kind = classify_server_line(*line);
      if (kind == ServerLineKind::kEvent) {
        waited_event_seen = waited_event_seen || is_waited_event(*line);
        continue;
      }
      if (kind != ServerLineKind::kOk) all_ok = false;
      break;
    }
    if (is_quit(command)) return all_ok ? kAllOk : kSomeErr;
  }
  if (!options.wait_topic.empty() && !waited_event_seen) {
    for (;;) {
      const auto line = connection.read_line();
      if (!line) {
        std::cerr << "rac-console: the server closed the connection before event '"
                  << options.wait_topic << "'\n";
        return kConnectionLost;
      }
      output << *line << '\n' << std::flush;
      if (is_waited_event(*line)) break;
    }
  }
  return all_ok ? kAllOk : kSomeErr;
}

}  // namespace rac::console::tool
