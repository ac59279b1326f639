// rac-console on a terminal: a pty stands in for the operator's terminal, so libedit runs for
// real (line editing, history file, events printed above the prompt).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <stdlib.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <fstream>
#include <string>
#include <vector>

#include "rt/core/process/child_process.hpp"
#include "tests/console/console_fixture.hpp"

namespace rac::console::test {
namespace {

// Poll rounds of 100 ms: only a guard against a hung child, never part of what is asserted.
constexpr int kMaxPollRounds = 100;

class Terminal {
 public:
  Terminal() {
    master_.reset(::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC));
    EXPECT_GE(master_.get(), 0);
    EXPECT_EQ(::grantpt(master_.get()), 0);
    EXPECT_EQ(::unlockpt(master_.get()), 0);
    slave_name_ = ::ptsname(master_.get());
  }

  [[nodiscard]] const std::string& slave_name() const { return slave_name_; }
  void type(std::string_view keys) {
    EXPECT_EQ(::write(master_.get(), keys.data(), keys.size()), static_cast<ssize_t>(keys.size()));
  }
  /// Everything the program printed until `needle` appears (or the guard runs out).
  std::string read_until(std::string_view needle) {
    for (int round = 0; round < kMaxPollRounds && seen_.find(needle) == std::string::npos;
         ++round) {
      pollfd fd{master_.get(), POLLIN, 0};
      if (::poll(&fd, 1, 100) <= 0) continue;
      std::array<char, 1024> chunk{};
      const ssize_t n = ::read(master_.get(), chunk.data(), chunk.size());
      if (n <= 0) break;
      seen_.append(chunk.data(), static_cast<std::size_t>(n));
    }
    return seen_;
  }

 private:
  rac::rt::UniqueFd master_;
  std::string slave_name_;
  std::string seen_;
};

// Start rac-console with the pty slave as its stdin, stdout and stderr, in a new session so
// the pty becomes its controlling terminal.
rac::rt::ChildProcess spawn_on_terminal(const Terminal& terminal,
                                        const std::filesystem::path& socket,
                                        const std::filesystem::path& home) {
  return rac::rt::ChildProcess(rac::rt::SpawnOptions{
      .argv = {(rac::test::bin_dir() / "rac-console").string(), "--socket", socket.string()},
      .env = rac::rt::environment_with({"HOME=" + home.string(), "TERM=xterm"}),
      .in = rac::rt::Stdio::terminal(terminal.slave_name()),
      .out = rac::rt::Stdio::same_as_stdin(),
      .err = rac::rt::Stdio::same_as_stdin(),
      .group = rac::rt::SpawnOptions::Group::kOwnSession});
}

// The child's exit status; a child still running after the guard is killed (-1).
int exit_status(rac::rt::ChildProcess& child) {
  if (const auto status = child.wait_for(std::chrono::milliseconds(100) * kMaxPollRounds)) {
    return status->code;
  }
  (void)child.stop(std::chrono::seconds(0));
  return -1;
}

TEST(RacConsoleInteractive, EditsLinesPrintsRepliesAndEventsAndKeepsHistory) {
  ServerUnderTest cell_server;
  rac::test::TempDir home;
  Terminal terminal;
  auto console = spawn_on_terminal(terminal, cell_server.socket, home.path());
  EXPECT_NE(terminal.read_until("rac> ").find("RAC rac console protocol 1"), std::string::npos);
  terminal.type("statx\x7fus\r");  // a typo corrected with backspace: libedit edits the line
  EXPECT_NE(terminal.read_until("OK state=idle").find("OK state=idle"), std::string::npos)
      << terminal.read_until("OK state=idle");
  terminal.type("subscribe insert\r");
  EXPECT_NE(terminal.read_until("OK subscribed to insert").find("OK subscribed to insert"),
            std::string::npos);
  cell_server.server->publish_event("insert", "done ok");
  EXPECT_NE(terminal.read_until("EVENT insert done ok").find("EVENT insert done ok"),
            std::string::npos);
  terminal.type("\x04");  // Ctrl-D on an empty line ends the session
  EXPECT_EQ(exit_status(console), 0) << terminal.read_until("never");
  std::ifstream history(home / ".rac_console_history");
  std::string all((std::istreambuf_iterator<char>(history)), std::istreambuf_iterator<char>());
  EXPECT_NE(all.find("status"), std::string::npos) << all;
  EXPECT_NE(all.find("subscribe"), std::string::npos) << all;
}

TEST(RacConsoleInteractive, TabCompletesCommandsSubcommandsAndArgumentChoicesNotFileNames) {
  ServerUnderTest cell_server;
  rac::test::TempDir home;
  Terminal terminal;
  auto console = spawn_on_terminal(terminal, cell_server.socket, home.path());
  terminal.read_until("rac> ");
  terminal.type("stat\t\r");  // one match: the command name is completed
  EXPECT_NE(terminal.read_until("OK state=idle").find("OK state=idle"), std::string::npos)
      << terminal.read_until("OK state=idle");
  terminal.type("kb sh\t\r");  // a group's subcommand
  EXPECT_NE(terminal.read_until("OK patterns=0").find("OK patterns=0"), std::string::npos)
      << terminal.read_until("OK patterns=0");
  terminal.type("learn sto\t\r");  // an argument the server lists as a choice
  EXPECT_NE(terminal.read_until("OK learning stop").find("OK learning stop"), std::string::npos)
      << terminal.read_until("OK learning stop");
  // A word nothing completes stays as typed (no file name is put in).
  terminal.type("/et\t\r");
  EXPECT_NE(terminal.read_until("ERR unknown-command '/et'").find("ERR unknown-command '/et'"),
            std::string::npos)
      << terminal.read_until("ERR unknown-command '/et'");
  terminal.type("\x04");
  EXPECT_EQ(exit_status(console), 0) << terminal.read_until("never");
}

TEST(RacConsoleInteractive, ExitsThreeWhenTheServerGoesAway) {
  auto cell_server = std::make_unique<ServerUnderTest>();
  rac::test::TempDir home;
  Terminal terminal;
  auto console = spawn_on_terminal(terminal, cell_server->socket, home.path());
  terminal.read_until("rac> ");
  cell_server.reset();  // the daemon stops
  EXPECT_EQ(exit_status(console), 3) << terminal.read_until("never");
}

}  // namespace
}  // namespace rac::console::test
