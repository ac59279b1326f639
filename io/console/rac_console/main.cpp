// rac-console: the operator's client for the controller's console (io/console/line_protocol.hpp).
//   rac-console [--socket PATH | --tcp PORT] [--wait-event TOPIC] [COMMAND WORDS...]
// With COMMAND WORDS, or when stdin is not a terminal (`echo status | rac-console`), it runs in
// pipe mode (see pipe_mode.hpp for the exit status); on a terminal it is interactive.
// TCP (loopback only) reads the token from $RAC_CONSOLE_TOKEN, never from the command line,
// where other users could read it in the process list.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/cli.hpp"
#include "io/console/client_connection.hpp"
#include "io/console/console_error.hpp"
#include "io/console/line_protocol.hpp"
#include "io/console/rac_console/interactive_mode.hpp"
#include "io/console/rac_console/pipe_mode.hpp"
#include "io/console/socket_path.hpp"

namespace {

using rac::console::ClientConnection;
using rac::console::ServerLineKind;
namespace tool = rac::console::tool;

struct Options {
  std::string socket = rac::console::default_socket_path().string();
  std::uint16_t tcp_port = 0;
  std::string wait_topic;
  std::vector<std::string> command;
};

ClientConnection connect(const Options& options) {
  if (options.tcp_port != 0) return ClientConnection::connect_tcp("127.0.0.1", options.tcp_port);
  return ClientConnection::connect_unix(options.socket);
}

// Read the banner and, over TCP, authenticate. @return the banner, or nullopt after printing why
// not.
std::optional<std::string> greet(ClientConnection& connection, const Options& options) {
  auto banner = connection.read_line();
  if (!banner || rac::console::classify_server_line(*banner) != ServerLineKind::kBanner) {
    std::cerr << "rac-console: the server did not greet: " << banner.value_or("(closed)") << '\n';
    return std::nullopt;
  }
  if (options.tcp_port == 0) return banner;
  const char* token = std::getenv("RAC_CONSOLE_TOKEN");
  if (token == nullptr) {
    std::cerr << "rac-console: --tcp needs the token in $RAC_CONSOLE_TOKEN\n";
    return std::nullopt;
  }
  const auto reply =
      connection.send_line(std::string("auth ") + token) ? connection.read_reply() : std::nullopt;
  if (!reply || rac::console::classify_server_line(*reply) != ServerLineKind::kOk) {
    std::cerr << "rac-console: authentication failed: " << reply.value_or("(closed)") << '\n';
    return std::nullopt;
  }
  return banner;
}

std::string join_command(const std::vector<std::string>& words) {
  std::string line;
  for (const auto& word : words) {
    if (!line.empty()) line += ' ';
    line += rac::console::quote_word(word);
  }
  return line + '\n';
}

}  // namespace

int main(int argc, char** argv) {
  Options options;
  CLI::App app{"rac-console: operator console of the Robotic Assembly Controller"};
  rac::cli::prepare(app, "rac-console");
  app.footer(
      "Exit codes: 0 ok, 1 a command was refused (ERR) or a job --wait-event waited for ended "
      "failed or cancelled, 2 usage error or no connection, 3 connection lost.");
  app.add_option("--socket", options.socket, "console socket path")->capture_default_str();
  app.add_option("--tcp", options.tcp_port,
                 "connect to 127.0.0.1:PORT (token in $RAC_CONSOLE_TOKEN)")
      ->check(CLI::Range(1, 65535));
  app.add_option("--wait-event", options.wait_topic,
                 "pipe mode: after the last command, wait for an EVENT with this topic");
  app.add_option("command", options.command, "one command to run (pipe mode)");
  RAC_CLI_PARSE(app, argc, argv);

  try {
    ClientConnection connection = connect(options);
    const auto banner = greet(connection, options);
    if (!banner) return tool::kUsageOrConnect;
    tool::PipeOptions pipe{options.wait_topic};
    if (!options.command.empty()) {
      std::istringstream input(join_command(options.command));
      return tool::run_pipe_mode(connection, input, std::cout, pipe);
    }
    if (::isatty(STDIN_FILENO) == 0)
      return tool::run_pipe_mode(connection, std::cin, std::cout, pipe);
    std::cout << *banner << '\n';
    return tool::run_interactive_mode(connection);
  } catch (const rac::console::ConsoleError& e) {
    std::cerr << "rac-console: " << e.what() << '\n';
    return tool::kUsageOrConnect;
  }
}
