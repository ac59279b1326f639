#pragma once
// Safety as one table: for each SafetyCause, who trips it, what it does to the arm, what clears
// it, and what the report, the console and the desk call it. Every part of the cell that trips,
// acts on, clears or names a cause reads its row here; nothing else decides it:
//
//   trips         the sampler thread (evaluate_cycle(), once per 8 kHz cycle: the sample's
//                 limits and the ALTER link's fault), the NNC worker's AlterMotionPort::move, the
//                 insertion procedure, the operator's console; each site names its cause only
//   effect        the safe state the sampler thread asks of the ALTER scheduler, every cycle
//   cleared_when  CellController::reset() asks condition_gone() of each active cause
//   name, words   report.json's fault records and results, the console, the desk
//
// The README's safety paragraph is this table (readme_safety_paragraph(); a test compares them),
// and tests/cell/safety/test_safety_table.cpp walks it row by row.
//
// Thread rules: all data is constexpr; every function is noexcept and allocation-free (RT safe)
// except readme_safety_paragraph().
#include <array>
#include <cstdint>
#include <string>
#include <string_view>

#include "rt/cell/safety/safety.hpp"
#include "rt/core/clock.hpp"

namespace rac::cell {

/// Who trips a cause: the one kind of place in the code that calls Safety::trip for it.
enum class TripSite : std::uint8_t {
  kSamplerCycle,  // the sampler thread, from the cycle's sample (evaluate_cycle)
  kAlterLink,     // the sampler thread, from the ALTER scheduler's fault flag (evaluate_cycle)
  kMotionPort,    // the NNC worker's AlterMotionPort::move, before or while it sends a move
  kInsertion,     // the insertion procedure, after a step
  kOperator,      // the console's stop / estop (and `rac run` after an unclean stop), on the
                  // cell's clock
};

/// What an active cause does to the arm.
enum class SafeEffect : std::uint8_t {
  kZeroIncrementsNow,  // from the next ALTER reply on: zero increments (the move in flight is
                       // cut), the NNC pauses at its next step
  kHoldAfterStep,      // the step in progress finishes (the increment it posted is sent and
                       // confirmed, its reading taken), then zero increments and the NNC holds
};

/// The condition the operator's reset needs to clear a cause (ClearFacts says which hold).
enum class ClearWhen : std::uint8_t {
  kForceBelowLimit,    // no wrench component at its limit in the sampler's latest reading
  kSensorHealthy,      // the sensor neither stale, nor saturated, nor in DSP error
  kLinkHealthy,        // the ALTER line whole and the scheduler's fault cleared
  kLineWhole,          // the ALTER line whole (not broken)
  kEStopAcknowledged,  // the console's `acknowledge estop`
  kOperatorReset,      // the operator's reset alone
};

/// The console's `safetystatus` word of a cause; the most severe active one is shown.
enum class SafetyStatus : std::uint8_t {
  kEmergencyStop,  // most severe
  kValEmergencyStop,
  kFault,
  kProtectiveStop,
  kOperatorStop,
  kNormal,  // no cause active
};

struct SafetyRow {
  SafetyCause cause;
  std::string_view name;  // report.json, console, log: to_string(SafetyCause)
  TripSite tripped_by;
  std::string_view trips_when;  // the condition, in words
  SafeEffect effect;
  ClearWhen cleared_when;
  std::string_view result;  // the insertion result it ends an insertion with
  int result_rank;          // several active: the lowest rank's result is the insertion's
  SafetyStatus status;
  bool alter_side;         // an ALTER-link fault: injected when a VAL fault was (fault_records)
  std::string_view words;  // the operator's words (desk); a %-conversion shows the value
};

// clang-format off
inline constexpr std::array<SafetyRow, kSafetyCauseCount> kSafetyTable{{
  {SafetyCause::kForceLimit, "force_limit", TripSite::kSamplerCycle,
   "a force component >= force_limit_lb or a moment component >= moment_limit_lbin (rac.toml)",
   SafeEffect::kZeroIncrementsNow, ClearWhen::kForceBelowLimit, "force_limit", 3,
   SafetyStatus::kProtectiveStop, false,
   "force limit reached (%.2f): stopped, reposition the peg"},
  {SafetyCause::kSensorFault, "sensor_fault", TripSite::kSamplerCycle,
   "the JR3 reading is stale, saturated or flagged by the DSP",
   SafeEffect::kZeroIncrementsNow, ClearWhen::kSensorHealthy, "sensor_fault", 4,
   SafetyStatus::kFault, false,
   "sensor fault: the JR3 reading is stale, saturated or in error"},
  {SafetyCause::kAlterAbort, "alter_abort", TripSite::kAlterLink,
   "the ALTER scheduler's fault: VAL aborted (its error code is the value), the line broke, VAL "
   "went silent, or two late replies in a row",
   SafeEffect::kZeroIncrementsNow, ClearWhen::kLinkHealthy, "alter_abort", 5,
   SafetyStatus::kFault, true,
   "VAL aborted the ALTER link (error %.0f)"},
  {SafetyCause::kAlterNearMisses, "alter_near_misses", TripSite::kAlterLink,
   "the deadline monitor's streak of near-misses (replies past the near-miss share of the host "
   "budget, in time)",
   SafeEffect::kZeroIncrementsNow, ClearWhen::kLinkHealthy, "alter_near_misses", 6,
   SafetyStatus::kFault, true,
   "ALTER replies kept nearly missing the 28 ms deadline"},
  {SafetyCause::kLinkLost, "link_lost", TripSite::kMotionPort,
   "a move went unconfirmed while the link went on, or the link left the active state and no "
   "fault of its own named a cause",
   SafeEffect::kZeroIncrementsNow, ClearWhen::kLineWhole, "alter_abort", 7,
   SafetyStatus::kFault, true,
   "ALTER link lost: the serial line broke or VAL went silent"},
  {SafetyCause::kOperatorStop, "operator_stop", TripSite::kOperator,
   "the operator's `stop`, or `rac run` restarted after an unclean stop",
   SafeEffect::kHoldAfterStep, ClearWhen::kOperatorReset, "stopped", 9,
   SafetyStatus::kOperatorStop, false,
   "operator stop: holding after the step"},
  {SafetyCause::kEmergencyStop, "estop", TripSite::kOperator,
   "the operator's `estop` (console or desk)",
   SafeEffect::kZeroIncrementsNow, ClearWhen::kEStopAcknowledged, "stopped", 9,
   SafetyStatus::kEmergencyStop, false,
   "emergency stop: zero increments, NNC paused"},
  {SafetyCause::kKnowledgeBaseError, "knowledge_base_error", TripSite::kInsertion,
   "the EKB could not be saved after an accepted pattern",
   SafeEffect::kZeroIncrementsNow, ClearWhen::kOperatorReset, "stopped", 9,
   SafetyStatus::kFault, false,
   "knowledge base error: it could not be saved"},
  {SafetyCause::kMotionEnvelope, "motion_envelope", TripSite::kMotionPort,
   "the next increment would leave the workspace box around the start pose (not sent)",
   SafeEffect::kZeroIncrementsNow, ClearWhen::kOperatorReset, "motion_envelope", 2,
   SafetyStatus::kProtectiveStop, false,
   "motion envelope: the next increment would leave the workspace box, not sent"},
  {SafetyCause::kValEStop, "val_estop", TripSite::kAlterLink,
   "VAL aborted ALTER for its own e-stop",
   SafeEffect::kZeroIncrementsNow, ClearWhen::kOperatorReset, "val_estop", 1,
   SafetyStatus::kValEmergencyStop, true,
   "VAL emergency stop: the controller stopped the arm, the operator must reset"},
  {SafetyCause::kErrorRecovery, "error_recovery", TripSite::kInsertion,
   "the selection's F = |wrench| after a move >= F_limit (the learning profile's): error recovery",
   SafeEffect::kZeroIncrementsNow, ClearWhen::kOperatorReset, "force_limit", 3,
   SafetyStatus::kProtectiveStop, false,
   "error recovery: F reached the selection's limit (%.2f), reposition the peg"},
}};
// clang-format on

/// The row of `cause` (kCount: the force limit's row is never returned for it; callers pass
/// causes below kCount).
[[nodiscard]] constexpr const SafetyRow& row(SafetyCause cause) noexcept {
  return kSafetyTable[static_cast<std::size_t>(cause)];
}
[[nodiscard]] constexpr std::uint32_t bit(SafetyCause cause) noexcept {
  return 1u << static_cast<unsigned>(cause);
}
/// The causes whose effect is `effect`, as an active-mask.
[[nodiscard]] constexpr std::uint32_t causes_with(SafeEffect effect) noexcept {
  std::uint32_t mask = 0;
  for (const auto& r : kSafetyTable) mask |= r.effect == effect ? bit(r.cause) : 0u;
  return mask;
}

namespace safety_table_checks {
constexpr bool rows_in_enum_order() {
  for (std::size_t i = 0; i < kSafetyTable.size(); ++i) {
    if (static_cast<std::size_t>(kSafetyTable[i].cause) != i) return false;
  }
  return true;
}
constexpr bool names_unique() {
  for (std::size_t i = 0; i < kSafetyTable.size(); ++i) {
    for (std::size_t j = i + 1; j < kSafetyTable.size(); ++j) {
      if (kSafetyTable[i].name == kSafetyTable[j].name) return false;
    }
  }
  return true;
}
static_assert(rows_in_enum_order(), "kSafetyTable: one row per SafetyCause, in enum order");
static_assert(names_unique(), "kSafetyTable: every cause has its own name");
static_assert(kSafetyCauseCount <= 32, "the active mask is 32 bits");
}  // namespace safety_table_checks

/// What the ALTER scheduler must do, from the active causes.
struct SafeStateDemand {
  bool zero_increments = false;  // a kZeroIncrementsNow cause is active
  bool hold_after_step = false;  // a kHoldAfterStep cause is active
};
[[nodiscard]] constexpr SafeStateDemand demand_of(std::uint32_t active_mask) noexcept {
  return {(active_mask & causes_with(SafeEffect::kZeroIncrementsNow)) != 0,
          (active_mask & causes_with(SafeEffect::kHoldAfterStep)) != 0};
}

/// What the sampler thread saw in one cycle, for evaluate_cycle().
struct CycleFacts {
  bool over_force_limit = false;   // the sample's kOverForceLimit flag
  double largest_component = 0;    // max |component| of the wrench [lb, lb·in]
  bool sensor_fault = false;       // the sample's kSensorFault flag
  std::uint32_t sample_flags = 0;  // the sample's flags word
  bool alter_fault = false;        // AlterScheduler::fault()
  std::uint8_t abort_code = 0;     // AlterScheduler::fault_abort_code()
  bool near_miss_streak = false;   // AlterScheduler::near_miss_fault()
};

/// The ALTER fault's cause: VAL's e-stop needs the operator, a near-miss streak is the host's
/// lateness, any other abort (or two late replies) the link's.
[[nodiscard]] SafetyCause alter_fault_cause(std::uint8_t abort_code,
                                            bool near_miss_streak) noexcept;

/// The sampler thread's once-per-cycle evaluation: trips the kSamplerCycle and kAlterLink rows
/// from `facts` at `now` (the cycle's start on the cell's clock), and returns the safe state
/// the ALTER scheduler must keep. RT safe: no allocation, no lock.
SafeStateDemand evaluate_cycle(Safety& safety, const CycleFacts& facts, rt::Nanos now) noexcept;

/// The insertion result of the active causes: the lowest-ranked row's, "stopped" for none.
[[nodiscard]] std::string_view insertion_result(std::uint32_t active_mask) noexcept;

/// The console's safetystatus of the active causes (the most severe row's; kNormal for none).
[[nodiscard]] SafetyStatus safety_status_of(std::uint32_t active_mask) noexcept;
/// "EMERGENCY_STOP", ..., "NORMAL".
[[nodiscard]] std::string_view to_string(SafetyStatus status) noexcept;

/// Which reset conditions hold now (CellController::reset fills it).
struct ClearFacts {
  bool force_below_limit = false;
  bool sensor_healthy = false;
  bool line_whole = false;
  bool link_fault_cleared = false;
  bool estop_acknowledged = false;
};
[[nodiscard]] bool condition_gone(ClearWhen when, const ClearFacts& facts) noexcept;
/// The reset's verdict on one cause: its row's condition is gone.
[[nodiscard]] inline bool condition_gone(SafetyCause cause, const ClearFacts& facts) noexcept {
  return condition_gone(row(cause).cleared_when, facts);
}

[[nodiscard]] std::string_view to_string(TripSite site) noexcept;
[[nodiscard]] std::string_view to_string(SafeEffect effect) noexcept;
[[nodiscard]] std::string_view to_string(ClearWhen when) noexcept;

/// The README's safety paragraph (markdown), generated from the table. Not RT.
[[nodiscard]] std::string readme_safety_paragraph();

}  // namespace rac::cell
