// The real rac-console executable in pipe mode against a real server.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <string>
#include <vector>

#include "rt/core/process/child_process.hpp"
#include "tests/console/console_fixture.hpp"

namespace rac::console::test {
namespace {

struct ConsoleRun {
  int status = -1;  // exit status, or -1 when it did not exit normally
  std::string out;
  std::string err;
};

// ConsoleRun rac-console with `args`, feeding `input` on stdin (a pipe, so pipe mode).
ConsoleRun run_console(const std::vector<std::string>& args, const std::string& input) {
  rac::rt::SpawnOptions o{.argv = {(rac::test::bin_dir() / "rac-console").string()}};
  o.argv.insert(o.argv.end(), args.begin(), args.end());
  const auto r = rac::rt::run_to_end(o, input, std::chrono::seconds(120));
  return ConsoleRun{r.status.code, r.out, r.err};
}

class RacConsoleTest : public ::testing::Test {
 protected:
  ServerUnderTest cell_server_;
  std::vector<std::string> socket_args_{"--socket", cell_server_.socket.string()};

  ConsoleRun pipe(const std::string& input, std::vector<std::string> extra = {}) {
    std::vector<std::string> args = socket_args_;
    args.insert(args.end(), extra.begin(), extra.end());
    return run_console(args, input);
  }
};

TEST_F(RacConsoleTest, PrintsTheReplyAndExitsZeroWhenAllAreOk) {
  const ConsoleRun run = pipe("status\n");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out, "OK state=idle\n");
}

TEST_F(RacConsoleTest, ExitsOneWhenAnyReplyIsErr) {
  const ConsoleRun run = pipe("status\nnope\nplace 1 2 3\n");
  EXPECT_EQ(run.status, 1);
  EXPECT_EQ(run.out,
            "OK state=idle\nERR unknown-command 'nope' is not a command; 'help' lists them\n"
            "OK placed 1 2 3\n");
}

TEST_F(RacConsoleTest, SkipsBlankAndCommentLinesAndHandlesALastLineWithoutNewline) {
  const ConsoleRun run = pipe("\n# campaign notes\n  \nlearn on\nstatus");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out, "OK learning on\nOK state=idle\n");
}

TEST_F(RacConsoleTest, ReportsBadLinesFromStdinAsErr) {
  // Built in place: GCC 12 at -O1 reports a false -Warray-bounds on string(300, 'x') + "...".
  std::string input(300, 'x');
  input.append("\nstatus \x01\nstatus\n");
  const ConsoleRun run = pipe(input);
  EXPECT_EQ(run.status, 1);
  EXPECT_EQ(run.out,
            "ERR line-too-long line of 300 bytes; the limit is 256\n"
            "ERR bad-bytes byte 0x01 at offset 7 is not printable ASCII\nOK state=idle\n");
}

TEST_F(RacConsoleTest, RunsOneCommandGivenAsArguments) {
  const ConsoleRun run = pipe("", {"kb", "load", "my kb.ekb"});
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out, "OK loaded my kb.ekb\n");
}

TEST_F(RacConsoleTest, TakesNegativeNumbersAsCommandWordsNotOptions) {
  const ConsoleRun run = pipe("", {"place", "-2.5", "-2.5", "0"});
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out, "OK placed -2.5 -2.5 0\n");
}

TEST_F(RacConsoleTest, StopsAfterQuit) {
  const ConsoleRun run = pipe("quit\nstatus\n");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out, "OK bye\n");
}

TEST_F(RacConsoleTest, WaitsForTheEventOfALongCommand) {
  const ConsoleRun run = pipe("tick\n", {"--wait-event", "tick"});
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out, "OK started tick\nEVENT tick done ticked\n");
}

TEST_F(RacConsoleTest, PrintsEventsThatArriveBetweenReplies) {
  const ConsoleRun run = pipe("subscribe tick\ntick\nstatus\n", {"--wait-event", "tick"});
  EXPECT_EQ(run.status, 0) << run.err;
  // The event may come before or after status's reply; it is printed either way, once.
  EXPECT_NE(run.out.find("EVENT tick done ticked\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("OK started tick\n"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("OK state=idle\n"), std::string::npos) << run.out;
}

TEST(RacConsole, ExitsTwoNamingThePathWhenNoServerListens) {
  rac::test::TempDir dir;
  const auto missing = (dir / "nobody.sock").string();
  const ConsoleRun run = run_console({"--socket", missing}, "status\n");
  EXPECT_EQ(run.status, 2);
  EXPECT_NE(run.err.find(missing), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("No such file or directory"), std::string::npos) << run.err;
}

TEST(RacConsole, FindsTheServerAtTheSharedDefaultPath) {
  rac::test::TempDir runtime;
  ::setenv("XDG_RUNTIME_DIR", runtime.path().c_str(), 1);
  ServerConfig config;  // socket_path from default_socket_path()
  config.socket_path = default_socket_path();
  ASSERT_EQ(config.socket_path, runtime / "rac/console.sock");
  LogCapture log;
  config.log = log.sink();
  TestCell cell;
  ConsoleServer server(config, make_test_registry(cell));
  server.start();
  const ConsoleRun run = run_console({}, "status\n");  // inherits XDG_RUNTIME_DIR; no --socket
  ::unsetenv("XDG_RUNTIME_DIR");
  EXPECT_EQ(run.status, 0) << run.err;
  EXPECT_EQ(run.out, "OK state=idle\n");
}

TEST(RacConsole, AuthenticatesOverTcpWithTheTokenFromTheEnvironment) {
  ServerConfig config;
  config.tcp = TcpListenerConfig{"127.0.0.1", 0, "tcp-token-for-the-test"};
  ServerUnderTest cell_server(config);
  const std::string port = std::to_string(cell_server.server->tcp_port());
  ::setenv("RAC_CONSOLE_TOKEN", "tcp-token-for-the-test", 1);
  const ConsoleRun good = run_console({"--tcp", port}, "status\n");
  ::setenv("RAC_CONSOLE_TOKEN", "wrong-token-for-the-test", 1);
  const ConsoleRun bad = run_console({"--tcp", port}, "status\n");
  ::unsetenv("RAC_CONSOLE_TOKEN");
  EXPECT_EQ(good.status, 0) << good.err;
  EXPECT_EQ(good.out, "OK state=idle\n");
  EXPECT_EQ(bad.status, 2);
  EXPECT_NE(bad.err.find("ERR unauthorised wrong token"), std::string::npos) << bad.err;
}

}  // namespace
}  // namespace rac::console::test
