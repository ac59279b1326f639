#pragma once
// Counts heap allocations made through operator new, per thread, so a test can prove that a
// real-time loop allocates nothing after start-up. Linking rac_test_support replaces the
// global operator new/delete (they forward to malloc/free and count).
#include <cstdint>

namespace rac::test {

/// Allocations made by the calling thread since it started.
std::uint64_t thread_allocations() noexcept;
/// Allocations made by all threads since the process started.
std::uint64_t total_allocations() noexcept;

/// Counts the allocations the calling thread makes while it is alive.
class AllocationScope {
 public:
  AllocationScope() noexcept : start_(thread_allocations()) {}
  [[nodiscard]] std::uint64_t count() const noexcept { return thread_allocations() - start_; }

 private:
  std::uint64_t start_;
};

}  // namespace rac::test
