#pragma once
// Latest-value mailbox: one writer publishes state, one reader takes the newest copy.
//
// A triple buffer. The writer owns one slot, the reader owns one, and the third sits in the
// middle; publishing swaps the writer's slot with the middle one and marks it fresh, reading
// swaps the middle one with the reader's when it is fresh. Neither side ever waits for the
// other, nothing allocates, and a slow reader just skips values (which is what "latest
// value" means). Every slot access is ordered by the acq_rel exchange on `middle_`, so this is
// race-free under ThreadSanitizer too.
#include <array>
#include <atomic>
#include <cstdint>
#include <type_traits>

namespace rac::rt {

template <typename T>
class Mailbox {
  static_assert(std::is_trivially_copyable_v<T>, "mailbox values are copied on RT threads");

 public:
  Mailbox() = default;
  explicit Mailbox(const T& initial) { slots_.fill(initial); }
  Mailbox(const Mailbox&) = delete;
  Mailbox& operator=(const Mailbox&) = delete;

  /// Writer thread only. RT safe: wait-free, no allocation.
  void publish(const T& value) noexcept {
    slots_[write_] = value;
    const std::uint8_t prev = middle_.exchange(write_ | kFresh, std::memory_order_acq_rel);
    write_ = prev & kIndexMask;
    published_.fetch_add(1, std::memory_order_relaxed);
  }

  /// Reader thread only. RT safe: wait-free. Returns the newest published value (the last one
  /// read if nothing new arrived; the initial value before anything was published).
  [[nodiscard]] const T& read() noexcept {
    if ((middle_.load(std::memory_order_relaxed) & kFresh) != 0) {
      const std::uint8_t prev = middle_.exchange(read_, std::memory_order_acq_rel);
      read_ = prev & kIndexMask;
    }
    return slots_[read_];
  }

  /// Reader thread only: true when a value newer than the last read() is waiting.
  [[nodiscard]] bool has_new() const noexcept {
    return (middle_.load(std::memory_order_acquire) & kFresh) != 0;
  }

  /// Any thread: how many values were published.
  [[nodiscard]] std::uint64_t published() const noexcept {
    return published_.load(std::memory_order_relaxed);
  }

 private:
  static constexpr std::uint8_t kFresh = 0x4;
  static constexpr std::uint8_t kIndexMask = 0x3;
  std::array<T, 3> slots_{};
  std::uint8_t write_ = 0;               // writer-owned slot
  std::uint8_t read_ = 1;                // reader-owned slot
  std::atomic<std::uint8_t> middle_{2};  // shared slot index | kFresh
  std::atomic<std::uint64_t> published_{0};
};

}  // namespace rac::rt
