#pragma once
// The `rac run` daemon as a child process for the desk's end-to-end tests (simulated cell,
// lock-step clock, its console socket and output in the test's own directory), stopped with
// SIGTERM as systemd would.
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "rt/core/process/child_process.hpp"
#include "tests/support/temp_dir.hpp"

namespace rac::test::desk {

class DeskDaemon {
 public:
  /// Starts `rac run --clock sim --socket DIR/console.sock --out DIR/out --config-dir CONFIG`
  /// plus `extra` (e.g. {"--desk", "127.0.0.1:0"}); CONFIG defaults to the source tree's.
  DeskDaemon(const TempDir& dir, const std::vector<std::string>& extra,
             std::filesystem::path config_dir = {});
  DeskDaemon(const DeskDaemon&) = delete;
  DeskDaemon& operator=(const DeskDaemon&) = delete;
  ~DeskDaemon();

  /// Waits until the daemon printed its console line; returns the desk's port when it printed
  /// "rac: desk on http://ADDR:PORT/" before it, 0 when it did not, nullopt when the daemon
  /// exited or timed out (log() says why).
  std::optional<std::uint16_t> wait_ready(std::chrono::seconds timeout);
  /// Waits for the daemon to exit; its exit code, or nullopt on timeout.
  std::optional<int> wait_exit(std::chrono::seconds timeout);
  [[nodiscard]] std::string log() const;
  [[nodiscard]] const std::filesystem::path& socket() const { return socket_; }

 private:
  std::filesystem::path socket_, log_;
  rt::ChildProcess child_;  // stopped with SIGTERM (SIGKILL after 10 s) on destruction
};

/// A copy of the source tree's config/ under `dir`, with `replace` applied to rac.toml
/// (each pair: text to find, its replacement).
std::filesystem::path config_copy(const TempDir& dir,
                                  const std::vector<std::pair<std::string, std::string>>& replace);

}  // namespace rac::test::desk
