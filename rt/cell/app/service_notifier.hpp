#pragma once
// The daemon's side of systemd's Type=notify protocol (sd_notify(3), libsystemd): READY=1 once
// the loops run and the console listens, STATUS= lines, STOPPING=1, and WATCHDOG=1 keep-alives
// when the unit sets WatchdogSec=. The keep-alive is fed from the drain thread only when the
// sampler loop has advanced (CellController::set_heartbeat), so a stalled or dead RT loop
// stops it and systemd restarts the daemon, which comes up in the safe state. Outside systemd
// (no $NOTIFY_SOCKET) every call does nothing. Never called from an RT thread.
#include <atomic>
#include <cstdint>
#include <string>

namespace rac::cell {

class ServiceNotifier {
 public:
  ServiceNotifier();
  /// READY=1 with a STATUS line.
  void ready(const std::string& status);
  void status(const std::string& status);
  void stopping();
  /// WATCHDOG=1, at most every quarter of the watchdog interval. Thread-safe.
  void keep_alive();
  /// The unit's WatchdogSec in µs, 0 when no watchdog is asked for.
  [[nodiscard]] std::uint64_t watchdog_usec() const noexcept { return watchdog_usec_; }

 private:
  std::uint64_t watchdog_usec_ = 0;
  std::atomic<std::int64_t> last_keep_alive_ns_{0};
};

}  // namespace rac::cell
