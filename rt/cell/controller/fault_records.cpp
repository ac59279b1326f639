#include "rt/cell/controller/fault_records.hpp"

#include <cstdio>

#include "io/val/alter_messages.hpp"
#include "rt/cell/safety/safety_table.hpp"
#include "rt/cell/sampler/wrench_sample.hpp"

namespace rac::cell {
namespace {

// A link event's cause in the report's words, or "" for an event that is not a fault.
std::string link_cause(const LinkEvent& e) {
  switch (e.kind) {
    case LinkEventKind::kAbort:
      return e.code == static_cast<std::uint32_t>(val::AbortCode::kEStop) ? "val_estop"
                                                                          : "alter_abort";
    case LinkEventKind::kSilence:
    case LinkEventKind::kLineBroken:
      return "link_lost";
    case LinkEventKind::kNearMiss:
      return "near_miss";
    case LinkEventKind::kLate:
      return "late_reply";
    case LinkEventKind::kDeadlineFault:
      return "alter_near_misses";
    case LinkEventKind::kRepeated:
      return "repeated_request";
    case LinkEventKind::kBadMessage:
      return "bad_message";
    case LinkEventKind::kAlterStarted:
    case LinkEventKind::kNoAlter:
    case LinkEventKind::kClamped:
      return "";
  }
  return "";
}

// The figure a link event carries: a turnaround [ms], VAL's abort code or the line's errno.
std::optional<double> link_value(const LinkEvent& e) {
  switch (e.kind) {
    case LinkEventKind::kNearMiss:
    case LinkEventKind::kLate:
    case LinkEventKind::kRepeated:
      return rt::to_millis(e.value);
    case LinkEventKind::kAbort:
    case LinkEventKind::kLineBroken:
    case LinkEventKind::kBadMessage:
      return static_cast<double>(e.code);
    default:
      return std::nullopt;
  }
}

std::string_view effect_words(SafeEffect effect) noexcept {
  return effect == SafeEffect::kHoldAfterStep
             ? "hold after the step (then zero increments, NNC paused)"
             : "safe state (zero increments, NNC paused)";
}

}  // namespace

bool alter_side(SafetyCause cause) noexcept {
  return cause < SafetyCause::kCount && row(cause).alter_side;  // the safety table's column
}

FaultRecord safety_trip_record(const SafetyEvent& trip, bool injected,
                               const std::string& injected_by) {
  FaultRecord r;
  r.kind = FaultRecordKind::kSafetyTrip;
  r.time_s = rt::to_seconds(trip.first_time);
  r.cause = std::string(to_string(trip.cause));
  r.injected = injected;
  char head[160];
  std::snprintf(head, sizeof head, "t=%.3f safety %s ", r.time_s, r.cause.c_str());
  std::string what;
  if (trip.cause == SafetyCause::kSensorFault) {
    // The value is the sampler's flags word: in words, and whether we caused it.
    const auto flags = static_cast<std::uint32_t>(trip.value);
    r.flags = sample_flag_words(flags);
    char hex[24];
    std::snprintf(hex, sizeof hex, "flags=0x%x (", flags);
    what = hex + describe_sample_flags(flags) + "), " +
           (injected ? "injected (" + injected_by + ")" : std::string("not injected"));
  } else {
    r.value = trip.value;
    char v[48];
    std::snprintf(v, sizeof v, "value=%.3f", trip.value);
    what = v;
  }
  r.detail = head + what + ": " + std::string(effect_words(row(trip.cause).effect));
  return r;
}

std::string link_event_text(const LinkEvent& e) {
  char t[32];
  std::snprintf(t, sizeof t, "t=%.3f link ", rt::to_seconds(e.time));
  return t + describe(e);  // the scheduler's own wording (alter_events.cpp)
}

std::optional<FaultRecord> link_fault_record(const LinkEvent& e, bool injected) {
  std::string cause = link_cause(e);
  if (cause.empty()) return std::nullopt;
  FaultRecord r;
  r.kind = FaultRecordKind::kLinkEvent;
  r.time_s = rt::to_seconds(e.time);
  r.cause = std::move(cause);
  r.value = link_value(e);
  r.injected = injected;
  r.detail = link_event_text(e);
  return r;
}

}  // namespace rac::cell
