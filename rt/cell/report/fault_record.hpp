#pragma once
// One fault as the report carries it (report.json "faults", docs/report.schema.json): what
// happened, when on the cell's clock, in which insertion, why in the report's own vocabulary,
// whether it was injected, and the line people read (the log and the console's `faults`).
// The controller builds each record where the fault is seen (rt/cell/controller); the text
// is made from the record's fields there, never parsed back.
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rac::cell {

enum class FaultRecordKind : std::uint8_t {
  kSafetyTrip,        // a safety cause latched: the cell went to its safe state
  kLinkEvent,         // the ALTER link saw a fault: late reply, repeat, bad frame, abort, silence
  kFaultInjected,     // an injected fault was sent to its side (the host, VAL or the JR3)
  kInjectionRefused,  // an injected fault could not be sent (refused, or not on these links)
  kMotionEnvelope,    // a move was refused before it was sent: it would have left the envelope
  kAlterSession,      // an ALTER session did not start
  kKnowledgeBase,     // the knowledge base could not be saved
};

/// "safety_trip", "link_event", "fault_injected", "injection_refused", "motion_envelope",
/// "alter_session", "knowledge_base" (report.json's "kind").
std::string_view to_string(FaultRecordKind kind) noexcept;

struct FaultRecord {
  FaultRecordKind kind{};
  /// The insertion (1-based, as the report numbers them) it happened in; nullopt outside one.
  std::optional<int> insertion;
  double time_s = 0;  // on the cell's clock [s] (simulated time on the lock-step clock)
  /// Why, in the report's words: a safety trip's cause as the insertion results name it
  /// (force_limit, sensor_fault, alter_abort, alter_near_misses, link_lost, val_estop, estop,
  /// operator_stop, motion_envelope, knowledge_base_error); a link event's (late_reply,
  /// near_miss, repeated_request, bad_message, alter_abort, val_estop, link_lost,
  /// alter_near_misses); an injection's fault kind as `--inject` spells it (sensor-freeze, ...).
  std::string cause;
  std::optional<double> value;  // the figure behind it: a force [lb], VAL's code, a turnaround [ms]
  std::vector<std::string> flags;  // a sensor trip's sampler flags as words (sample_flag_words)
  bool injected = false;           // caused by an injected fault (see cell_controller.hpp)
  std::string detail;              // the human line, as the log and the console show it
};

}  // namespace rac::cell
