#pragma once
// What crosses the ALTER scheduler's boundary: motion commands in (from the NNC worker),
// completions, link status and link events out. All trivially copyable, so they travel
// through rac::rt::SpscChannel / rac::rt::Mailbox without allocation.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

#include "io/val/alter_messages.hpp"
#include "io/val/frame_codec.hpp"
#include "rt/core/clock.hpp"

namespace rac::cell {

/// One motion for one ALTER cycle, from the NNC worker. `seq` is the NNC's own number
/// (strictly increasing); `increment` is in the ALTER mode's frame [mm], [deg].
struct MotionCommand {
  std::uint64_t seq = 0;
  val::Increment increment;
};

enum class CompletionOutcome : std::uint8_t {
  kApplied,      // VAL's "last applied" field confirmed the reply that carried the command
  kUnconfirmed,  // the link ended (silence, line break) before VAL could confirm it: the NNC
                 // must look at the pose; the scheduler never resends such a command
};

/// Back to the NNC: which motion happened, in which request, and where the arm was after it.
struct MotionCompletion {
  std::uint64_t command_seq = 0;  // MotionCommand::seq
  std::uint64_t request_seq = 0;  // the host's number of the VAL request whose reply carried it
  CompletionOutcome outcome = CompletionOutcome::kApplied;
  bool clamped = false;        // the increment was clamped to the per-cycle limits
  val::Increment sent;         // the increment as sent (after clamping) [mm], [deg]
  val::Pose pose;              // VAL's pose in the confirming request [mm], [deg]
  rt::Nanos confirmed_at = 0;  // clock time of the confirming message [ns]
};

enum class LinkState : std::uint8_t {
  kWaitingForStart,  // no ALTER session yet
  kActive,           // requests are being answered
  kEnded,            // VAL sent NOALTER (normal end)
  kAborted,          // VAL sent an abort (see LinkStatus::last_abort)
  kSilent,           // VAL stopped sending requests (no request within the silence timeout)
  kLineBroken,       // the line hung up or failed; the line must be reopened
};

/// Latest link state (Mailbox, written by the ALTER thread).
struct LinkStatus {
  LinkState state = LinkState::kWaitingForStart;
  bool fault = false;       // abort, silence, line break or two near-misses in a row
  bool safe_state = false;  // zero increments are being sent (fault or external request)
  val::AlterMode mode;
  std::uint64_t sessions = 0;  // ALTER handshakes completed
  std::uint64_t requests = 0;  // requests answered (repeats included)
  std::uint64_t repeated = 0;  // repeated requests received (VAL saw a late reply)
  std::uint64_t aborts = 0;
  std::uint64_t clamped = 0;       // commands clamped to the per-cycle limits
  std::uint64_t bad_messages = 0;  // frames whose data failed to parse, or unexpected messages
  std::uint64_t last_request_seq = 0;
  std::uint8_t last_abort = 0;    // val::AbortCode of the last abort, 0 = none
  val::Pose pose;                 // VAL's latest pose
  rt::Nanos last_request_at = 0;  // clock time the latest request was read [ns]
  rt::Nanos host_budget = 0;      // nominal host budget [ns]
  val::FrameStats rx;             // the host's frame decoder
};

enum class LinkEventKind : std::uint8_t {
  kAlterStarted,   // handshake done (code = mode byte)
  kAbort,          // VAL aborted (code = val::AbortCode)
  kNoAlter,        // VAL ended ALTER normally
  kSilence,        // no request within the silence timeout
  kLineBroken,     // the line hung up (code = errno or 0)
  kNearMiss,       // turnaround above the near-miss share of the budget
  kLate,           // turnaround above the host budget
  kDeadlineFault,  // the deadline monitor raised the fault (two near-misses/misses in a row)
  kRepeated,       // VAL repeated a request (it saw a late reply)
  kClamped,        // a command was clamped to the per-cycle limits
  kBadMessage,     // a frame's data did not parse (code = val::ParseError)
};

/// For the operator and the log (SpscChannel, drained by a non-real-time thread).
struct LinkEvent {
  LinkEventKind kind = LinkEventKind::kAlterStarted;
  rt::Nanos time = 0;             // clock time [ns]
  std::uint64_t request_seq = 0;  // the request concerned, 0 = none
  std::uint32_t code = 0;         // see LinkEventKind
  rt::Nanos value = 0;            // turnaround [ns] for kNearMiss / kLate / kRepeated (the
                                  // host's turnaround of the reply VAL saw late)
};

/// Host-side fault injection: stall (or corrupt) the reply on chosen cycles. Cycles are the
/// scheduler's answered-request count, 1-based (cycles_answered() + 1 is the next one).
/// Consecutive cycles whose reply the host stalls (host-side fault injection).
struct StallWindow {
  rt::Nanos stall = 0;            // extra delay before the reply is written [ns]
  std::uint64_t first = 0;        // first stalled cycle, 0 = none
  std::uint32_t count = 0;        // number of consecutive stalled cycles
};

struct HostFaultPlan {
  /// Every planned stall window (a second one never replaces the first); unused: count 0.
  static constexpr std::size_t kMaxStalls = 16;
  std::array<StallWindow, kMaxStalls> stalls{};
  std::uint64_t corrupt_first = 0;  // first cycle whose reply goes out with a bad check byte
  std::uint32_t corrupt_count = 0;
};

}  // namespace rac::cell

namespace rac::cell {

/// One line for the operator: "ALTER abort from VAL: reply timeout (request 11)". Not RT.
[[nodiscard]] std::string describe(const LinkEvent& event);
/// "waiting for start", "active", ... Not RT.
[[nodiscard]] std::string_view to_string(LinkState state) noexcept;

}  // namespace rac::cell
