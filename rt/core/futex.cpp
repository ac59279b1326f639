#include "rt/core/futex.hpp"

#include <linux/futex.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <climits>
#include <ctime>

namespace rac::rt {

static_assert(sizeof(std::atomic<std::uint32_t>) == sizeof(std::uint32_t) &&
                  std::atomic<std::uint32_t>::is_always_lock_free,
              "futex words must be plain lock-free 32-bit integers");

void futex_wait(std::atomic<std::uint32_t>& word, std::uint32_t expected,
                Nanos timeout) noexcept {
  timespec ts{};
  timespec* pts = nullptr;
  if (timeout > 0) {
    ts.tv_sec = static_cast<time_t>(timeout / kNanosPerSecond);
    ts.tv_nsec = static_cast<long>(timeout % kNanosPerSecond);
    pts = &ts;
  }
  // Not FUTEX_PRIVATE: the word may live in shared memory mapped by several processes.
  ::syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAIT, expected, pts,
            nullptr, 0);
}

void futex_wake_all(std::atomic<std::uint32_t>& word) noexcept {
  ::syscall(SYS_futex, reinterpret_cast<std::uint32_t*>(&word), FUTEX_WAKE, INT_MAX, nullptr,
            nullptr, 0);
}

}  // namespace rac::rt
