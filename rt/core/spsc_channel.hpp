#pragma once
// Single-producer/single-consumer channel between two threads (one of them real-time).
//
// A thin wrapper over moodycamel::ReaderWriterQueue that removes the allocating calls:
// capacity is reserved at construction and only try_enqueue is used, so a full channel drops
// the new item (and counts the drop) instead of allocating or blocking the producer.
#include <readerwriterqueue.h>

#include <atomic>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <type_traits>
#include <utility>

#if defined(RAC_TSAN)
#include <sanitizer/tsan_interface.h>
#endif

namespace rac::rt {

namespace detail {
// The queue hands its slots over with std::atomic_thread_fence, which GCC's ThreadSanitizer
// cannot model: without help it sees every item written by the producer and read by the
// consumer as a race (suppressed in tests/tsan.supp, but each one costs a report: 191 378 in a
// minute of the controller's 8 kHz loops, enough to starve the threads under test). In the
// TSan build the channel tells TSan the order the fences give: the producer releases after an
// item is in and acquires what the consumer has read before reusing a slot; the consumer
// acquires before it reads. Compiled only into the TSan build; nothing changes elsewhere.
inline void tsan_release([[maybe_unused]] void* handover) noexcept {
#if defined(RAC_TSAN)
  __tsan_release(handover);
#endif
}
inline void tsan_acquire([[maybe_unused]] void* handover) noexcept {
#if defined(RAC_TSAN)
  __tsan_acquire(handover);
#endif
}
}  // namespace detail

template <typename T>
class SpscChannel {
  static_assert(std::is_nothrow_move_constructible_v<T>,
                "items cross an RT thread: moving them must not throw");

 public:
  /// Not RT: allocates the ring for `capacity` items once.
  explicit SpscChannel(std::size_t capacity) : queue_(capacity), capacity_(capacity) {}
  SpscChannel(const SpscChannel&) = delete;
  SpscChannel& operator=(const SpscChannel&) = delete;

  /// Producer thread only. RT safe: never allocates, never blocks.
  /// @return false when full: the item is dropped and counted in drops().
  [[nodiscard]] bool try_push(T item) noexcept {
    detail::tsan_acquire(&consumed_);
    if (queue_.try_enqueue(std::move(item))) {
      detail::tsan_release(&produced_);
      return true;
    }
    drops_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }

  /// Consumer thread only. RT safe: never allocates, never blocks.
  [[nodiscard]] std::optional<T> try_pop() noexcept {
    T item;
    detail::tsan_acquire(&produced_);
    if (queue_.try_dequeue(item)) {
      detail::tsan_release(&consumed_);
      return item;
    }
    return std::nullopt;
  }

  /// Consumer thread only: the next item without removing it, or nullptr.
  [[nodiscard]] T* peek() noexcept {
    detail::tsan_acquire(&produced_);
    return queue_.peek();
  }

  /// Consumer thread only. Approximate when called from the producer.
  [[nodiscard]] std::size_t size_approx() const noexcept { return queue_.size_approx(); }
  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }
  /// Any thread: items dropped because the channel was full.
  [[nodiscard]] std::uint64_t drops() const noexcept {
    return drops_.load(std::memory_order_relaxed);
  }

 private:
  moodycamel::ReaderWriterQueue<T> queue_;
  std::size_t capacity_;
  std::atomic<std::uint64_t> drops_{0};
  // Addresses only: what the TSan build's hand-over annotations name (detail::tsan_*).
  char produced_ = 0;
  char consumed_ = 0;
};

}  // namespace rac::rt
