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

namespace rac::rt {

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
    if (queue_.try_enqueue(std::move(item))) return true;
    drops_.fetch_add(1, std::memory_order_relaxed);
    return false;
  }

  /// Consumer thread only. RT safe: never allocates, never blocks.
  [[nodiscard]] std::optional<T> try_pop() noexcept {
    T item;
    if (queue_.try_dequeue(item)) return item;
    return std::nullopt;
  }

  /// Consumer thread only: the next item without removing it, or nullptr.
  [[nodiscard]] T* peek() noexcept { return queue_.peek(); }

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
};

}  // namespace rac::rt
