#pragma once
// Test support for the console suites: a command registry shaped like the controller's (with
// counters that prove whether a handler ran), a log capture, and a server in a unique TempDir.
#include <atomic>
#include <condition_variable>
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <vector>

#include "io/console/command_registry.hpp"
#include "io/console/console_server.hpp"
#include "io/console/job_runner.hpp"
#include "tests/support/temp_dir.hpp"

namespace rac::console::test {

// The TCP listener's token in the tests that turn TCP on.
inline constexpr const char* kToken = "s3cret-token-0123456789";

/// Collects the server's log lines; wait_for() blocks until one contains a needle.
class LogCapture {
 public:
  [[nodiscard]] std::function<void(std::string_view)> sink();
  /// True once a line containing `needle` was logged (waits; the deadline only guards a hang).
  [[nodiscard]] bool wait_for(std::string_view needle);
  [[nodiscard]] bool contains(std::string_view needle);

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::string> lines_;
};

/// Counters and the job runner the test commands use.
struct TestCell {
  std::atomic<int> place_calls{0};
  std::atomic<int> learn_calls{0};
  std::atomic<int> estop_calls{0};
  void release_slow();
  std::mutex slow_mutex;
  std::condition_variable_any slow_released;
  bool slow_release = false;  // guarded by slow_mutex
  std::unique_ptr<JobRunner> jobs;
};

/// status, estop (an emergency command), place dx dy drz, learn on|off|start|stop, kb load|save
/// FILE, kb show, echo [word..], boom (throws), multiline (returns text with a newline), slow (job
/// until release_slow), tick (job that ends at once).
[[nodiscard]] CommandRegistry make_test_registry(TestCell& cell);

/// A running server on <TempDir>/console.sock with the test registry, logging into `log`.
struct ServerUnderTest {
  explicit ServerUnderTest(ServerConfig config = {});
  ~ServerUnderTest();

  rac::test::TempDir dir;
  LogCapture log;
  TestCell cell;
  std::unique_ptr<ConsoleServer> server;
  std::filesystem::path socket;
};

/// A config whose socket lives in `dir`.
[[nodiscard]] ServerConfig config_in(const rac::test::TempDir& dir, LogCapture& log);

}  // namespace rac::console::test
