#pragma once
// A view of one JR3 sensor data area: kDataAreaWords 32-bit slots, each holding one 16-bit DSP
// word in its low half (see memory_map.hpp). The view does not own the memory: it is a POSIX
// shm segment (simulated DSP), the PCI resource mapped through sysfs (hardware), or memory the
// caller owns (tests, benchmarks, rac-latency, an embedded emulator).
//
// Every access is a single 32-bit atomic load or store (relaxed, plus the fences the callers
// place), which on x86 is one plain `mov`: safe across processes and threads, and a single bus
// cycle on the PCI card. Thread rule: any thread; RT safe (no allocation, no lock, no syscall).
#include <atomic>
#include <cstddef>
#include <cstdint>

#include "io/jr3/memory_map.hpp"

namespace rac::jr3 {

class DataArea {
 public:
  DataArea() = default;
  /// @param words  kDataAreaWords slots, 4-byte aligned, valid for the view's lifetime.
  explicit DataArea(void* words) noexcept : words_(static_cast<std::uint32_t*>(words)) {}

  [[nodiscard]] bool valid() const noexcept { return words_ != nullptr; }

  /// The 16-bit word at `off` (offset in words, < kDataAreaWords).
  [[nodiscard]] std::uint16_t load(std::uint32_t off) const noexcept {
    return static_cast<std::uint16_t>(slot(off).load(std::memory_order_relaxed));
  }
  [[nodiscard]] std::int16_t load_signed(std::uint32_t off) const noexcept {
    return static_cast<std::int16_t>(load(off));
  }
  void store(std::uint32_t off, std::uint16_t value) const noexcept {
    slot(off).store(value, std::memory_order_relaxed);
  }
  void store_signed(std::uint32_t off, std::int16_t value) const noexcept {
    store(off, static_cast<std::uint16_t>(value));
  }
  /// Acquire / release variants for the words that publish a sample (count1, update seq).
  [[nodiscard]] std::uint16_t load_acquire(std::uint32_t off) const noexcept {
    return static_cast<std::uint16_t>(slot(off).load(std::memory_order_acquire));
  }
  void store_release(std::uint32_t off, std::uint16_t value) const noexcept {
    slot(off).store(value, std::memory_order_release);
  }

  [[nodiscard]] void* data() const noexcept { return words_; }

 private:
  [[nodiscard]] std::atomic_ref<std::uint32_t> slot(std::uint32_t off) const noexcept {
    return std::atomic_ref<std::uint32_t>(words_[off]);
  }
  std::uint32_t* words_ = nullptr;
};

/// Counts → engineering units for one channel: counts · full_scale / 16384.
constexpr double counts_to_units(std::int16_t counts, double full_scale) noexcept {
  return static_cast<double>(counts) * full_scale / kCountsPerFullScale;
}
/// Engineering units → counts, rounded and clamped to the 16-bit range.
std::int16_t units_to_counts(double value, double full_scale) noexcept;

}  // namespace rac::jr3
