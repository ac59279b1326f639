// The Unix socket file on disk: where it goes, its mode, stale files, live servers, and things
// in the way.
#include <gtest/gtest.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cstring>
#include <fstream>

#include "io/console/console_error.hpp"
#include "io/console/console_server.hpp"
#include "tests/console/console_client_helpers.hpp"
#include "tests/console/console_fixture.hpp"

namespace rac::console::test {
namespace {

mode_t mode_of(const std::filesystem::path& path) {
  struct stat info {};
  EXPECT_EQ(::stat(path.c_str(), &info), 0) << path;
  return info.st_mode & 07777;
}

// A socket file nobody listens on: bound, then closed without unlink (a crashed daemon).
void leave_stale_socket(const std::filesystem::path& path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM, 0);
  ASSERT_GE(fd, 0);
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::strncpy(address.sun_path, path.c_str(), sizeof address.sun_path - 1);
  ASSERT_EQ(::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address), 0);
  ::close(fd);
  ASSERT_TRUE(std::filesystem::is_socket(path));
}

std::string start_error(const ServerConfig& config) {
  try {
    ConsoleServer server(config, CommandRegistry{});
    server.start();
  } catch (const ConsoleError& e) {
    return e.what();
  }
  return "started";
}

TEST(ConsoleSocketFile, CreatesTheDirectoryAndGivesTheSocketMode0660) {
  rac::test::TempDir dir;
  LogCapture log;
  ServerConfig config = config_in(dir, log);
  config.socket_path = dir / "run/rac/console.sock";
  ServerUnderTest cell_server(config);
  EXPECT_TRUE(std::filesystem::is_socket(config.socket_path));
  EXPECT_EQ(mode_of(config.socket_path), 0660u);
  EXPECT_EQ(mode_of(dir / "run/rac"), 0770u);
  auto client = greeted(config.socket_path);
  EXPECT_EQ(ask(client, "status"), "OK state=idle");
}

TEST(ConsoleSocketFile, RemovesTheSocketFileOnStop) {
  ServerUnderTest cell_server;
  ASSERT_TRUE(std::filesystem::is_socket(cell_server.socket));
  cell_server.server->stop();
  EXPECT_FALSE(std::filesystem::exists(cell_server.socket));
  cell_server.server->stop();  // idempotent
}

TEST(ConsoleSocketFile, StopClosesConnectedClientsAndALaterStartWorks) {
  rac::test::TempDir dir;
  LogCapture log;
  const ServerConfig config = config_in(dir, log);
  {
    TestCell cell;
    ConsoleServer server(config, make_test_registry(cell));
    server.start();
    auto client = greeted(config.socket_path);
    ASSERT_TRUE(client.send_line("subscribe"));
    ASSERT_TRUE(client.read_line());
    server.stop();
    EXPECT_FALSE(client.read_line());  // end of stream, not a hang
    EXPECT_TRUE(log.contains("closed by server shutdown"));
    server.publish_event("insert", "after stop");  // a no-op, not a crash
  }
  TestCell cell;
  ConsoleServer again(config, make_test_registry(cell));
  again.start();  // the path is free again (no stale file left behind)
  auto client = greeted(config.socket_path);
  EXPECT_EQ(ask(client, "status"), "OK state=idle");
}

TEST(ConsoleSocketFile, ReplacesAStaleSocketNobodyListensOn) {
  rac::test::TempDir dir;
  leave_stale_socket(dir / "console.sock");
  LogCapture log;
  ServerConfig config = config_in(dir, log);
  ServerUnderTest cell_server(config);
  EXPECT_TRUE(log.contains("removed stale socket"));
  auto client = greeted(config.socket_path);
  EXPECT_EQ(ask(client, "status"), "OK state=idle");
}

TEST(ConsoleSocketFile, RefusesToStealTheSocketOfALiveServer) {
  ServerUnderTest first;
  LogCapture log;
  ServerConfig config;
  config.socket_path = first.socket;
  config.log = log.sink();
  EXPECT_NE(start_error(config).find("another server is listening on it"), std::string::npos);
  auto client = greeted(first.socket);  // the first server is untouched
  EXPECT_EQ(ask(client, "status"), "OK state=idle");
}

TEST(ConsoleSocketFile, LeavesAFileThatIsNotASocketAlone) {
  rac::test::TempDir dir;
  std::ofstream(dir / "console.sock") << "operator notes\n";
  LogCapture log;
  const std::string error = start_error(config_in(dir, log));
  EXPECT_NE(error.find("not a socket is in the way"), std::string::npos) << error;
  std::ifstream kept(dir / "console.sock");
  std::string text;
  std::getline(kept, text);
  EXPECT_EQ(text, "operator notes");
}

TEST(ConsoleSocketFile, RefusesAPathLongerThanSunPath) {
  rac::test::TempDir dir;
  LogCapture log;
  ServerConfig config = config_in(dir, log);
  config.socket_path = dir / std::string(120, 's');
  try {
    ConsoleServer server(config, CommandRegistry{});
    FAIL() << "accepted a path sun_path cannot hold";
  } catch (const ConsoleError& e) {
    EXPECT_NE(std::string(e.what()).find("at most 107"), std::string::npos) << e.what();
  }
}

TEST(ConsoleSocketFile, DefaultPathIsUnderXdgRuntimeDirElseRun) {
  const char* saved = std::getenv("XDG_RUNTIME_DIR");
  const std::string restore = saved != nullptr ? saved : "";
  ::setenv("XDG_RUNTIME_DIR", "/run/user/1000", 1);
  EXPECT_EQ(default_socket_path(), "/run/user/1000/rac/console.sock");
  ::setenv("XDG_RUNTIME_DIR", "relative", 1);
  EXPECT_EQ(default_socket_path(), "/run/rac/console.sock");
  ::unsetenv("XDG_RUNTIME_DIR");
  EXPECT_EQ(default_socket_path(), "/run/rac/console.sock");
  if (saved != nullptr) ::setenv("XDG_RUNTIME_DIR", restore.c_str(), 1);
}

}  // namespace
}  // namespace rac::console::test
