#pragma once
// Safety has the last word on every path of the cell.
//
// Every condition that must stop the arm trips a cause here: the force or moment limit, a
// sensor fault, an ALTER abort or near-miss streak, a broken or silent link, the operator's
// stop or e-stop, an e-stop on VAL's side, a knowledge base error, a move that would leave
// the motion envelope, the selection's error-recovery limit. Who trips each, what it does, what
// clears it and what it is called is one table, rt/cell/safety/safety_table.hpp. While any cause is
// active the cell is in its safe state: the sampler thread evaluates the table every cycle (125 us)
// and sets the ALTER scheduler's safe state from the active causes' rows (the scheduler itself
// never looks at Safety: it reads its own safe-state flag when it prepares each reply); the
// insertion step (insertion_step.cpp) sees motion_allowed() false before its next move and the
// motion port (AlterMotionPort) takes no new move; the drain thread logs the event with its cause,
// and the console refuses commands that move the arm, naming the active causes. No
// cause touches the knowledge base (the EKB is saved after every accepted pattern, before
// the next motion), so none loses it.
//
// Leaving the safe state is the operator's `reset`, and only for causes whose condition is
// gone (reset() asks a CauseCheck for each one; the cell's reset answers from each cause's
// row, condition_gone() in safety_table.hpp).
//
// Thread rules: trip() is wait-free and allocation-free, callable from any thread including
// the RT loops. motion_allowed()/active() likewise. reset() is for the non-RT supervisor
// thread (it allocates its result and calls the CauseCheck); snapshot() and describe_active()
// are for non-RT readers. Each cause keeps its own latched record (first trip time, value,
// count), so several RT threads can trip at once without a shared queue.
#include <array>
#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

#include "rt/core/clock.hpp"

namespace rac::cell {

enum class SafetyCause : std::uint8_t {
  kForceLimit = 0,      // a force component >= force limit or a moment component >= moment limit
  kSensorFault,         // JR3 stale, DSP watchdog/error bits, saturation
  kAlterAbort,          // VAL aborted the ALTER link (error code in value)
  kAlterNearMisses,     // near-miss streak on the ALTER deadline
  kLinkLost,            // serial line broken, or VAL silent
  kOperatorStop,        // the operator's `stop`: finish the step, then hold
  kEmergencyStop,       // the operator's `estop`: safe state now
  kKnowledgeBaseError,  // the knowledge base could not be saved or is inconsistent
  kMotionEnvelope,      // a move would have left the workspace box around the start pose
  kValEStop,            // VAL aborted ALTER for an e-stop: the campaign ends, the operator acts
  kErrorRecovery,       // the pattern-motion selection's F >= F_limit (the profile's norm):
                        // stop, alert, reposition (BRIEF); not the sampler's per-component limit
  kCount
};
constexpr int kSafetyCauseCount = static_cast<int>(SafetyCause::kCount);

/// "force_limit", "sensor_fault", ... (the names reports and the console use).
std::string_view to_string(SafetyCause cause) noexcept;

/// A snapshot of one cause's latched record.
struct SafetyEvent {
  SafetyCause cause{};
  bool active = false;
  rt::Nanos first_time = 0;  // clock time of the first trip since the last reset (0 while
                             // an activation's first trip is still being recorded)
  double value = 0;          // e.g. the force [lb] that tripped it, or VAL's error code
  std::uint64_t count = 0;   // trips since the process started
};

class Safety {
 public:
  Safety() = default;
  Safety(const Safety&) = delete;
  Safety& operator=(const Safety&) = delete;

  /// Any thread, RT safe. Latches `cause`; the first trip's time and value are kept.
  void trip(SafetyCause cause, rt::Nanos time, double value = 0) noexcept;

  /// Any thread, RT safe: true when no cause is active.
  [[nodiscard]] bool motion_allowed() const noexcept {
    return active_mask_.load(std::memory_order_acquire) == 0;
  }
  [[nodiscard]] bool active(SafetyCause cause) const noexcept;
  [[nodiscard]] std::uint32_t active_mask() const noexcept {
    return active_mask_.load(std::memory_order_acquire);
  }

  /// Returns true when the condition behind `cause` is gone (e.g. the force is below the
  /// limit again, the link is back).
  using CauseCheck = std::function<bool(SafetyCause)>;
  struct ResetResult {
    std::vector<SafetyCause> cleared;
    std::vector<SafetyCause> still_active;  // their condition is still there
  };
  /// Supervisor thread. Clears every active cause whose condition `gone` says is gone.
  ResetResult reset(const CauseCheck& gone);

  /// Any thread (not RT: copies all records).
  [[nodiscard]] std::array<SafetyEvent, kSafetyCauseCount> snapshot() const noexcept;
  /// "force_limit,sensor_fault" or "none".
  [[nodiscard]] std::string describe_active() const;

 private:
  struct Record {
    std::atomic<bool> active{false};
    std::atomic<rt::Nanos> first_time{0};
    std::atomic<double> value{0};
    std::atomic<std::uint64_t> count{0};
  };
  std::array<Record, kSafetyCauseCount> records_{};
  std::atomic<std::uint32_t> active_mask_{0};
};

}  // namespace rac::cell
