#include "rt/cell/report/fault_record.hpp"

namespace rac::cell {

std::string_view to_string(FaultRecordKind kind) noexcept {
  switch (kind) {
    case FaultRecordKind::kSafetyTrip:
      return "safety_trip";
    case FaultRecordKind::kLinkEvent:
      return "link_event";
    case FaultRecordKind::kFaultInjected:
      return "fault_injected";
    case FaultRecordKind::kInjectionRefused:
      return "injection_refused";
    case FaultRecordKind::kMotionEnvelope:
      return "motion_envelope";
    case FaultRecordKind::kAlterSession:
      return "alter_session";
    case FaultRecordKind::kKnowledgeBase:
      return "knowledge_base";
  }
  return "unknown";
}

}  // namespace rac::cell
