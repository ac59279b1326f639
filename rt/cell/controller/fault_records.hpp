#pragma once
// The controller's faults as records (rt/cell/report/fault_record.hpp), built from what saw
// them: a safety latch's snapshot, an ALTER link event. Each record's `detail` is the line the
// log has always shown, made here from the same fields.
#include <cstdint>
#include <optional>
#include <string>

#include "rt/cell/alter/alter_types.hpp"
#include "rt/cell/report/fault_record.hpp"
#include "rt/cell/safety/safety.hpp"

namespace rac::cell {

/// Whether a cause belongs to the ALTER side (VAL, the line, the host's replies): alter_abort,
/// alter_near_misses, link_lost, val_estop.
[[nodiscard]] bool alter_side(SafetyCause cause) noexcept;

/// A safety trip: its cause, first trip time and value; for a sensor fault the value is the
/// sampler's flags word, given as words. `injected_by` names the injected fault it follows
/// ("" when none): the detail says "injected (...)" or "not injected" for sensor faults.
[[nodiscard]] FaultRecord safety_trip_record(const SafetyEvent& trip, bool injected,
                                             const std::string& injected_by);

/// The record of an ALTER link event that is a fault, nullopt for the others (ALTER started,
/// NOALTER, a clamped command).
[[nodiscard]] std::optional<FaultRecord> link_fault_record(const LinkEvent& event, bool injected);
/// The log line of any link event: "t=1.234 link <the scheduler's wording>".
[[nodiscard]] std::string link_event_text(const LinkEvent& event);

}  // namespace rac::cell
