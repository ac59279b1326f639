#include "rt/cell/insertion/insertion_result.hpp"

#include <array>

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

// The order is the precedence when several causes are active at once.
InsertionResult result_for(const Safety& safety) noexcept {
  if (safety.active(SafetyCause::kValEStop)) return InsertionResult::kValEStop;
  if (safety.active(SafetyCause::kMotionEnvelope)) return InsertionResult::kMotionEnvelope;
  if (safety.active(SafetyCause::kForceLimit)) return InsertionResult::kForceLimit;
  if (safety.active(SafetyCause::kSensorFault)) return InsertionResult::kSensorFault;
  if (safety.active(SafetyCause::kAlterNearMisses) && !safety.active(SafetyCause::kAlterAbort)) {
    return InsertionResult::kAlterNearMisses;
  }
  if (safety.active(SafetyCause::kAlterAbort) || safety.active(SafetyCause::kLinkLost)) {
    return InsertionResult::kAlterAbort;
  }
  return InsertionResult::kStopped;
}

}  // namespace rac::cell
