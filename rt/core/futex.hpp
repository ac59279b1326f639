#pragma once
// Process-shared futex wait/wake on a 32-bit atomic (Linux). RT safe: a syscall, no allocation.
#include <atomic>
#include <cstdint>

#include "rt/core/clock.hpp"

namespace rac::rt {

/// Waits while *word == expected, at most `timeout` ns of real time (<= 0: forever).
/// Spurious wake-ups happen: callers re-check their condition.
void futex_wait(std::atomic<std::uint32_t>& word, std::uint32_t expected,
                Nanos timeout = 0) noexcept;
/// Wakes every waiter on `word`.
void futex_wake_all(std::atomic<std::uint32_t>& word) noexcept;

}  // namespace rac::rt
