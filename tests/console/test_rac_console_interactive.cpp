// rac-console on a terminal: a pty stands in for the operator's terminal, so libedit runs for
// real (line editing, history file, events printed above the prompt).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include "tests/console/console_fixture.hpp"

extern char** environ;

namespace rac::console::test {
namespace {

// Poll rounds of 100 ms: only a guard against a hung child, never part of what is asserted.
constexpr int kMaxPollRounds = 100;

class Terminal {
 public:
  Terminal() {
    master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_CLOEXEC);
    EXPECT_GE(master_, 0);
    EXPECT_EQ(::grantpt(master_), 0);
    EXPECT_EQ(::unlockpt(master_), 0);
    slave_name_ = ::ptsname(master_);
  }
  Terminal(const Terminal&) = delete;
  Terminal& operator=(const Terminal&) = delete;
  ~Terminal() { ::close(master_); }

  [[nodiscard]] const std::string& slave_name() const { return slave_name_; }
  void type(std::string_view keys) {
    EXPECT_EQ(::write(master_, keys.data(), keys.size()), static_cast<ssize_t>(keys.size()));
  }
  /// Everything the program printed until `needle` appears (or the guard runs out).
  std::string read_until(std::string_view needle) {
    for (int round = 0; round < kMaxPollRounds && seen_.find(needle) == std::string::npos;
         ++round) {
      pollfd fd{master_, POLLIN, 0};
      if (::poll(&fd, 1, 100) <= 0) continue;
      std::array<char, 1024> chunk{};
      const ssize_t n = ::read(master_, chunk.data(), chunk.size());
      if (n <= 0) break;
      seen_.append(chunk.data(), static_cast<std::size_t>(n));
    }
    return seen_;
  }

 private:
  int master_ = -1;
  std::string slave_name_;
  std::string seen_;
};

// Start rac-console with the pty slave as its stdin, stdout and stderr.
pid_t spawn_on_terminal(const Terminal& terminal, const std::filesystem::path& socket,
                        const std::filesystem::path& home) {
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, terminal.slave_name().c_str(), O_RDWR,
                                   0);
  posix_spawn_file_actions_adddup2(&actions, STDIN_FILENO, STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, STDIN_FILENO, STDERR_FILENO);
  posix_spawnattr_t attributes;
  posix_spawnattr_init(&attributes);
  posix_spawnattr_setflags(&attributes, POSIX_SPAWN_SETSID);  // the pty becomes its terminal
  std::vector<std::string> env_text{"HOME=" + home.string(), "TERM=xterm"};
  for (char** e = environ; *e != nullptr; ++e) {
    if (std::strncmp(*e, "HOME=", 5) != 0 && std::strncmp(*e, "TERM=", 5) != 0)
      env_text.emplace_back(*e);
  }
  std::vector<char*> env;
  env.reserve(env_text.size() + 1);
  for (auto& entry : env_text) env.push_back(entry.data());
  env.push_back(nullptr);
  const std::string program = (rac::test::bin_dir() / "rac-console").string();
  std::string socket_text = socket.string();
  std::array<char*, 4> argv{const_cast<char*>(program.c_str()), const_cast<char*>("--socket"),
                            socket_text.data(), nullptr};
  pid_t pid = -1;
  EXPECT_EQ(::posix_spawn(&pid, program.c_str(), &actions, &attributes, argv.data(), env.data()),
            0);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attributes);
  return pid;
}

// The child's exit status; a child still running after the guard is killed (-1).
int exit_status(pid_t pid) {
  int status = 0;
  for (int round = 0; round < kMaxPollRounds; ++round) {
    if (::waitpid(pid, &status, WNOHANG) == pid)
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    ::poll(nullptr, 0, 100);
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return -1;
}

TEST(RacConsoleInteractive, EditsLinesPrintsRepliesAndEventsAndKeepsHistory) {
  ServerUnderTest cell_server;
  rac::test::TempDir home;
  Terminal terminal;
  const pid_t pid = spawn_on_terminal(terminal, cell_server.socket, home.path());
  ASSERT_GT(pid, 0);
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
  EXPECT_EQ(exit_status(pid), 0) << terminal.read_until("never");
  std::ifstream history(home / ".rac_console_history");
  std::string all((std::istreambuf_iterator<char>(history)), std::istreambuf_iterator<char>());
  EXPECT_NE(all.find("status"), std::string::npos) << all;
  EXPECT_NE(all.find("subscribe"), std::string::npos) << all;
}

TEST(RacConsoleInteractive, TabCompletesCommandsSubcommandsAndArgumentChoicesNotFileNames) {
  ServerUnderTest cell_server;
  rac::test::TempDir home;
  Terminal terminal;
  const pid_t pid = spawn_on_terminal(terminal, cell_server.socket, home.path());
  ASSERT_GT(pid, 0);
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
  EXPECT_EQ(exit_status(pid), 0) << terminal.read_until("never");
}

TEST(RacConsoleInteractive, ExitsThreeWhenTheServerGoesAway) {
  auto cell_server = std::make_unique<ServerUnderTest>();
  rac::test::TempDir home;
  Terminal terminal;
  const pid_t pid = spawn_on_terminal(terminal, cell_server->socket, home.path());
  ASSERT_GT(pid, 0);
  terminal.read_until("rac> ");
  cell_server.reset();  // the daemon stops
  EXPECT_EQ(exit_status(pid), 3) << terminal.read_until("never");
}

}  // namespace
}  // namespace rac::console::test
