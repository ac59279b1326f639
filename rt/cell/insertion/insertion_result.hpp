#pragma once
// How an insertion ended. The report's "result" column is to_string() of one of these, and
// only to_string() makes that text (the names are the report's API: docs/report.schema.json).
#include <cstdint>
#include <string_view>

#include "rt/cell/safety/safety.hpp"

namespace rac::cell {

enum class InsertionResult : std::uint8_t {
  kOk,               // "ok": the tip reached end_depth_mm below the top face
  kForceLimit,       // "force_limit": a force limit (the sampler's, or the selection's F_limit)
  kOscillation,      // "oscillation": back and forth without progress
  kTimeout,          // "timeout": the step limit
  kAlterAbort,       // "alter_abort": VAL aborted the ALTER link, or the link was lost
  kAlterNearMisses,  // "alter_near_misses": a near-miss streak on the ALTER deadline
  kSensorFault,      // "sensor_fault": the JR3 went stale, saturated or could not be tared
  kMotionEnvelope,   // "motion_envelope": a move would have left the workspace box
  kValEStop,         // "val_estop": an e-stop on VAL's side
  kStopped,          // "stopped": anything else (operator stop, KB error, no motion, not run)
};

/// "ok", "force_limit", ... as listed above.
[[nodiscard]] std::string_view to_string(InsertionResult result) noexcept;

/// The result for the safety cause that stopped an insertion: kStopped when none of the
/// causes with a result of their own is active.
[[nodiscard]] InsertionResult result_for(const Safety& safety) noexcept;

}  // namespace rac::cell
