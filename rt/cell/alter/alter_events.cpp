#include <cstdio>

#include "rt/cell/alter/alter_types.hpp"

namespace rac::cell {

std::string_view to_string(LinkState state) noexcept {
  switch (state) {
    case LinkState::kWaitingForStart:
      return "waiting for start";
    case LinkState::kActive:
      return "active";
    case LinkState::kEnded:
      return "ended (NOALTER)";
    case LinkState::kAborted:
      return "aborted by VAL";
    case LinkState::kSilent:
      return "VAL silent";
    case LinkState::kLineBroken:
      return "line broken";
  }
  return "unknown";
}

std::string describe(const LinkEvent& e) {
  char buf[200];
  const auto seq = static_cast<unsigned long long>(e.request_seq);
  switch (e.kind) {
    case LinkEventKind::kAlterStarted:
      std::snprintf(buf, sizeof buf, "ALTER started (mode byte %u)", e.code);
      break;
    case LinkEventKind::kAbort:
      std::snprintf(buf, sizeof buf, "ALTER abort from VAL: %s (after request %llu); safe state",
                    std::string(val::to_string(static_cast<val::AbortCode>(e.code))).c_str(), seq);
      break;
    case LinkEventKind::kNoAlter:
      std::snprintf(buf, sizeof buf, "ALTER ended by VAL (NOALTER)");
      break;
    case LinkEventKind::kSilence:
      std::snprintf(buf, sizeof buf, "VAL silent: no ALTER request after request %llu; safe state",
                    seq);
      break;
    case LinkEventKind::kLineBroken:
      std::snprintf(buf, sizeof buf, "ALTER line broken (errno %u) after request %llu; safe state",
                    e.code, seq);
      break;
    case LinkEventKind::kNearMiss:
      std::snprintf(buf, sizeof buf, "near-miss: request %llu answered in %.3f ms", seq,
                    rt::to_millis(e.value));
      break;
    case LinkEventKind::kLate:
      std::snprintf(buf, sizeof buf, "late reply: request %llu answered in %.3f ms", seq,
                    rt::to_millis(e.value));
      break;
    case LinkEventKind::kDeadlineFault:
      std::snprintf(buf, sizeof buf,
                    "deadline fault: two near-misses or late replies in a row; safe state");
      break;
    case LinkEventKind::kRepeated:
      // The host's part of the late cycle: a turnaround far inside the budget means the reply
      // was late in the transport (or at the simulator, whose log says which).
      std::snprintf(
          buf, sizeof buf,
          "VAL repeated request seq %u (it saw a late reply; the host's turnaround for it "
          "was %.3f ms)",
          e.code, rt::to_millis(e.value));
      break;
    case LinkEventKind::kClamped:
      std::snprintf(buf, sizeof buf, "command clamped to the per-cycle limits in request %llu",
                    seq);
      break;
    case LinkEventKind::kBadMessage:
      std::snprintf(buf, sizeof buf, "bad ALTER message from VAL: %s",
                    std::string(val::to_string(static_cast<val::ParseError>(e.code))).c_str());
      break;
  }
  return buf;
}

}  // namespace rac::cell
