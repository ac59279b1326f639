// The daemon under systemd's Type=notify protocol, without systemd: the test plays systemd's
// part with its own $NOTIFY_SOCKET (a datagram socket) and $WATCHDOG_USEC, starts the real
// `rac run` (simulated cell, real clock: the 8 kHz sampler runs), and checks READY=1 once the
// console listens, WATCHDOG=1 keep-alives while the sampler loop runs, and that a daemon
// restarted after an unclean end (SIGKILL) comes up in the safe state (operator stop latched,
// said in its STATUS) while one restarted after a clean SIGTERM does not.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstring>
#include <optional>
#include <string>
#include <vector>

#include "rt/core/process/child_process.hpp"
#include "tests/support/temp_dir.hpp"

extern char** environ;

namespace {

using Clock = std::chrono::steady_clock;

// systemd's end of $NOTIFY_SOCKET.
class NotifySocket {
 public:
  explicit NotifySocket(const std::filesystem::path& path) : path_(path) {
    fd_ = ::socket(AF_UNIX, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    sockaddr_un addr{};
    addr.sun_family = AF_UNIX;
    std::strncpy(addr.sun_path, path.c_str(), sizeof addr.sun_path - 1);
    bound_ = fd_ >= 0 && ::bind(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof addr) == 0;
  }
  ~NotifySocket() {
    if (fd_ >= 0) ::close(fd_);
  }
  NotifySocket(const NotifySocket&) = delete;
  NotifySocket& operator=(const NotifySocket&) = delete;
  [[nodiscard]] bool bound() const { return bound_; }

  /// The next datagram holding `needle`, or "" after `timeout`.
  std::string wait_for(const std::string& needle, std::chrono::milliseconds timeout) {
    const auto until = Clock::now() + timeout;
    while (Clock::now() < until) {
      pollfd p{fd_, POLLIN, 0};
      const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(until - Clock::now());
      if (::poll(&p, 1, static_cast<int>(std::max<long>(1, left.count()))) <= 0) continue;
      char buf[4096];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, 0);
      if (n <= 0) continue;
      std::string message(buf, static_cast<std::size_t>(n));
      if (message.find(needle) != std::string::npos) return message;
    }
    return "";
  }

 private:
  std::filesystem::path path_;
  int fd_ = -1;
  bool bound_ = false;
};

class ServiceDaemon {
 public:
  ServiceDaemon(const rac::test::TempDir& dir, const std::string& notify_socket, int run) {
    const std::vector<std::string> args{(rac::test::bin_dir() / "rac").string(),
                                        "run",
                                        "--clock",
                                        "real",
                                        "--socket",
                                        (dir / "console.sock").string(),
                                        "--config-dir",
                                        (rac::test::source_dir() / "config").string(),
                                        "--out",
                                        (dir / "state").string()};
    std::vector<std::string> env{"NOTIFY_SOCKET=" + notify_socket, "WATCHDOG_USEC=400000"};
    for (char** e = environ; *e != nullptr; ++e) {
      if (std::strncmp(*e, "NOTIFY_SOCKET=", 14) != 0 && std::strncmp(*e, "WATCHDOG_", 9) != 0)
        env.emplace_back(*e);
    }
    log_ = dir / ("daemon-" + std::to_string(run) + ".log");
    child_.emplace(rac::rt::SpawnOptions{.argv = args,
                                         .env = std::move(env),
                                         .out = rac::rt::Stdio::to_file(log_),
                                         .err = rac::rt::Stdio::same_as_stdout()});
  }
  ~ServiceDaemon() { end(SIGKILL); }
  ServiceDaemon(const ServiceDaemon&) = delete;
  ServiceDaemon& operator=(const ServiceDaemon&) = delete;

  /// Sends `sig` and reaps the daemon. @return its exit status, -1 when a signal ended it.
  int end(int sig) {
    if (!child_ || child_->status()) return -1;
    (void)child_->signal(sig);
    return child_->wait().code;
  }
  [[nodiscard]] bool started() const { return child_.has_value(); }
  [[nodiscard]] std::string log() const {
    FILE* f = std::fopen(log_.c_str(), "r");
    std::string text;
    char buf[4096];
    while (f != nullptr && std::fgets(buf, sizeof buf, f) != nullptr) text += buf;
    if (f != nullptr) std::fclose(f);
    return text;
  }

 private:
  std::filesystem::path log_;
  std::optional<rac::rt::ChildProcess> child_;
};

constexpr auto kStartUp = std::chrono::milliseconds(90'000);  // cellsim, calibration, loaded host

TEST(Service, ReadyWatchdogAndASafeRestart) {
  rac::test::TempDir dir;
  NotifySocket systemd(dir / "notify.sock");
  ASSERT_TRUE(systemd.bound());
  const std::string notify = (dir / "notify.sock").string();
  {
    ServiceDaemon first(dir, notify, 1);
    ASSERT_TRUE(first.started());
    const std::string ready = systemd.wait_for("READY=1", kStartUp);
    ASSERT_NE(ready, "") << first.log();
    EXPECT_NE(ready.find("STATUS=console on"), std::string::npos) << ready;
    EXPECT_EQ(ready.find("restarted"), std::string::npos) << "a first start is not a restart";
    // Keep-alives follow while the sampler loop runs (at most every quarter of 400 ms).
    EXPECT_NE(systemd.wait_for("WATCHDOG=1", std::chrono::seconds(20)), "") << first.log();
    EXPECT_NE(systemd.wait_for("WATCHDOG=1", std::chrono::seconds(20)), "") << first.log();
    EXPECT_EQ(first.end(SIGKILL), -1);  // a crash: the running marker stays
  }
  {
    ServiceDaemon second(dir, notify, 2);
    const std::string ready = systemd.wait_for("READY=1", kStartUp);
    ASSERT_NE(ready, "") << second.log();
    EXPECT_NE(ready.find("restarted: safe state until reset"), std::string::npos) << ready;
    EXPECT_NE(second.log().find("holding in the safe state"), std::string::npos) << second.log();
    EXPECT_EQ(second.end(SIGTERM), 0) << second.log();  // a clean stop
    EXPECT_NE(systemd.wait_for("STOPPING=1", std::chrono::seconds(10)), "");
  }
  {
    ServiceDaemon third(dir, notify, 3);
    const std::string ready = systemd.wait_for("READY=1", kStartUp);
    ASSERT_NE(ready, "") << third.log();
    EXPECT_EQ(ready.find("restarted"), std::string::npos) << "after a clean stop: " << ready;
    EXPECT_EQ(third.end(SIGTERM), 0) << third.log();
  }
}

}  // namespace
