#include "rt/cell/safety/safety_table.hpp"

#include "io/val/alter_messages.hpp"

namespace rac::cell {

SafetyCause alter_fault_cause(std::uint8_t abort_code, bool near_miss_streak) noexcept {
  if (abort_code == static_cast<std::uint8_t>(val::AbortCode::kEStop))
    return SafetyCause::kValEStop;
  if (abort_code == 0 && near_miss_streak) return SafetyCause::kAlterNearMisses;
  return SafetyCause::kAlterAbort;
}

SafeStateDemand evaluate_cycle(Safety& safety, const CycleFacts& facts, rt::Nanos now) noexcept {
  static_assert(row(SafetyCause::kForceLimit).tripped_by == TripSite::kSamplerCycle);
  static_assert(row(SafetyCause::kSensorFault).tripped_by == TripSite::kSamplerCycle);
  if (facts.over_force_limit) safety.trip(SafetyCause::kForceLimit, now, facts.largest_component);
  if (facts.sensor_fault) safety.trip(SafetyCause::kSensorFault, now, facts.sample_flags);
  if (facts.alter_fault) {
    const SafetyCause cause = alter_fault_cause(facts.abort_code, facts.near_miss_streak);
    // Latched once per activation: the fault stays up until the operator's reset.
    if (!safety.active(cause)) safety.trip(cause, now, facts.abort_code);
  }
  return demand_of(safety.active_mask());
}

std::string_view insertion_result(std::uint32_t active_mask) noexcept {
  const SafetyRow* best = nullptr;
  for (const auto& r : kSafetyTable) {
    if ((active_mask & bit(r.cause)) == 0) continue;
    if (best == nullptr || r.result_rank < best->result_rank) best = &r;
  }
  return best == nullptr ? std::string_view("stopped") : best->result;
}

SafetyStatus safety_status_of(std::uint32_t active_mask) noexcept {
  SafetyStatus worst = SafetyStatus::kNormal;
  for (const auto& r : kSafetyTable) {
    if ((active_mask & bit(r.cause)) != 0 && r.status < worst) worst = r.status;
  }
  // A bit no row knows is a fault.
  constexpr std::uint32_t kKnown = (1u << kSafetyCauseCount) - 1;
  if ((active_mask & ~kKnown) != 0 && SafetyStatus::kFault < worst) worst = SafetyStatus::kFault;
  return worst;
}

std::string_view to_string(SafetyStatus status) noexcept {
  switch (status) {
    case SafetyStatus::kEmergencyStop:
      return "EMERGENCY_STOP";
    case SafetyStatus::kValEmergencyStop:
      return "VAL_EMERGENCY_STOP";
    case SafetyStatus::kFault:
      return "FAULT";
    case SafetyStatus::kProtectiveStop:
      return "PROTECTIVE_STOP";
    case SafetyStatus::kOperatorStop:
      return "OPERATOR_STOP";
    case SafetyStatus::kNormal:
      return "NORMAL";
  }
  return "FAULT";
}

bool condition_gone(ClearWhen when, const ClearFacts& f) noexcept {
  switch (when) {
    case ClearWhen::kForceBelowLimit:
      return f.force_below_limit;
    case ClearWhen::kSensorHealthy:
      return f.sensor_healthy;
    case ClearWhen::kLinkHealthy:
      return f.line_whole && f.link_fault_cleared;
    case ClearWhen::kLineWhole:
      return f.line_whole;
    case ClearWhen::kEStopAcknowledged:
      return f.estop_acknowledged;
    case ClearWhen::kOperatorReset:
      return true;
  }
  return false;
}

std::string_view to_string(TripSite site) noexcept {
  switch (site) {
    case TripSite::kSamplerCycle:
      return "the sampler thread, from the cycle's sample";
    case TripSite::kAlterLink:
      return "the sampler thread, from the ALTER scheduler's fault";
    case TripSite::kMotionPort:
      return "the NNC worker's motion port";
    case TripSite::kInsertion:
      return "the insertion procedure";
    case TripSite::kOperator:
      return "the operator";
  }
  return "?";
}

std::string_view to_string(SafeEffect effect) noexcept {
  switch (effect) {
    case SafeEffect::kZeroIncrementsNow:
      return "zero increments now";
    case SafeEffect::kHoldAfterStep:
      return "the step finishes, then zero increments";
  }
  return "?";
}

std::string_view to_string(ClearWhen when) noexcept {
  switch (when) {
    case ClearWhen::kForceBelowLimit:
      return "no component at its limit";
    case ClearWhen::kSensorHealthy:
      return "the sensor not stale, saturated or in error";
    case ClearWhen::kLinkHealthy:
      return "the line whole and the link's fault gone";
    case ClearWhen::kLineWhole:
      return "the line whole";
    case ClearWhen::kEStopAcknowledged:
      return "`acknowledge estop`";
    case ClearWhen::kOperatorReset:
      return "always";
  }
  return "?";
}

std::string readme_safety_paragraph() {
  std::string out =
      "Safety has the last word on every path: each cause below puts the cell into a safe state "
      "(zero increments, NNC paused, operator told) without losing the knowledge base. Leaving "
      "it is the operator's `reset`, and only for causes whose condition is gone. The table is "
      "`rt/cell/safety/safety_table.hpp` (a test checks this copy):\n\n"
      "| cause (report) | tripped by | when | effect | reset clears it when | insertion result "
      "|\n|---|---|---|---|---|---|\n";
  for (const auto& r : kSafetyTable) {
    out.append("| `").append(r.name).append("` | ").append(to_string(r.tripped_by));
    out.append(" | ").append(r.trips_when).append(" | ").append(to_string(r.effect));
    out.append(" | ").append(to_string(r.cleared_when)).append(" | `");
    out.append(r.result).append("` |\n");
  }
  return out;
}

}  // namespace rac::cell
