#include "rt/cell/insertion/insertion_result.hpp"

#include <array>

#include "rt/cell/safety/safety_table.hpp"

namespace rac::cell {
namespace {
constexpr std::array<std::string_view, 10> kNames = {
    "ok",           "force_limit",     "oscillation", "timeout", "alter_abort", "alter_near_misses",
    "sensor_fault", "motion_envelope", "val_estop",   "stopped"};
static_assert(kNames.size() == static_cast<std::size_t>(InsertionResult::kStopped) + 1);
}  // namespace

std::string_view to_string(InsertionResult result) noexcept {
  return kNames[static_cast<std::size_t>(result)];
}

// The safety table ranks the causes when several are active (safety_table.cpp): its word for
// the insertion's result, as the enum.
InsertionResult result_for(const Safety& safety) noexcept {
  const std::string_view name = insertion_result(safety.active_mask());
  for (std::size_t i = 0; i < kNames.size(); ++i) {
    if (kNames[i] == name) return static_cast<InsertionResult>(i);
  }
  return InsertionResult::kStopped;
}

}  // namespace rac::cell
