#include "rt/cell/app/service_notifier.hpp"

#include <systemd/sd-daemon.h>

#include <chrono>

namespace rac::cell {
namespace {

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

ServiceNotifier::ServiceNotifier() {
  std::uint64_t usec = 0;
  if (sd_watchdog_enabled(0, &usec) > 0) watchdog_usec_ = usec;
}

void ServiceNotifier::ready(const std::string& status) {
  (void)sd_notifyf(0, "READY=1\nSTATUS=%s", status.c_str());
}

void ServiceNotifier::status(const std::string& status) {
  (void)sd_notifyf(0, "STATUS=%s", status.c_str());
}

void ServiceNotifier::stopping() { (void)sd_notify(0, "STOPPING=1"); }

void ServiceNotifier::keep_alive() {
  if (watchdog_usec_ == 0) return;
  const std::int64_t now = now_ns();
  const auto quarter = static_cast<std::int64_t>(watchdog_usec_) * 1000 / 4;
  std::int64_t last = last_keep_alive_ns_.load(std::memory_order_relaxed);
  if (now - last < quarter) return;
  if (!last_keep_alive_ns_.compare_exchange_strong(last, now)) return;
  (void)sd_notify(0, "WATCHDOG=1");
}

}  // namespace rac::cell
