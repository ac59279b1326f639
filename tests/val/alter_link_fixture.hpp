#pragma once
// The fault tests' fixture: valsim as its own process on fresh pty pairs, the host's ALTER
// scheduler on its own thread on the ALTER line, and the supervisor terminal on the other
// line - every part real, at the real 28 ms period and the default baud rates.
#include <gtest/gtest.h>

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/val/sim/valsim_process.hpp"
#include "io/val/supervisor_terminal.hpp"
#include "rt/cell/alter/alter_scheduler.hpp"
#include "tests/support/stall_witness.hpp"
#include "tests/support/temp_dir.hpp"

namespace rac::test {

class AlterLinkTest : public ::testing::Test {
 protected:
  AlterLinkTest();
  ~AlterLinkTest() override;

  /// Starts valsim with `valsim_args` (SCHED_FIFO when allowed), opens both lines, starts
  /// the scheduler and calibrates the robot.
  void launch(const std::vector<std::string>& valsim_args = {});
  /// The NNC's k-th command (distinct per k, within the per-cycle limits).
  static val::Increment increment(std::uint64_t k);
  /// Pushes commands first..last.
  void push_commands(std::uint64_t first, std::uint64_t last);
  /// Supervisor command that must succeed.
  void supervise(const std::string& command);
  /// Waits (in periods, at most `max_periods`) until `done(status)`; drains events and
  /// completions meanwhile. @return the last status.
  template <typename Pred>
  cell::LinkStatus wait_until(Pred done, int max_periods);
  /// Waits for the link to leave kActive.
  cell::LinkStatus wait_for_end(int max_periods) {
    return wait_until([](const cell::LinkStatus& s) { return s.state != cell::LinkState::kActive; },
                      max_periods);
  }
  /// The first event of `kind` drained so far, if any.
  [[nodiscard]] std::optional<cell::LinkEvent> event(cell::LinkEventKind kind) const;
  /// Checks that the completions are commands 1..N in order, all applied, and that valsim's
  /// history holds exactly those increments in the same order (no duplicate, no gap).
  void expect_consistent_motion_history();
  void drain();
  /// "" when VAL saw at most `staged_late` late replies (the ones the test injected); else why
  /// a reply was late on the machine's account: VAL's own lag is already not charged, so an
  /// extra one was delayed by the host's descheduling or the pty's delivery on a loaded
  /// machine (both named with their figures).
  [[nodiscard]] std::string machine_delay_beyond(long staged_late);
  /// "" when the host saw what VAL sent last (an abort, a hang-up) within one period of its
  /// last request, or saw it late on its own account; else who held it, with the figures:
  /// VAL's own thread (it wrote it more than a period after that request), or the machine
  /// (the host read it more than kPromptRead after VAL's write while the stall witness, like
  /// the pty's SCHED_OTHER kernel worker, was kept from a CPU for about as long).
  /// `written_key` is valsim's status key for when VAL wrote it (real clock, ns).
  [[nodiscard]] std::string delivery_held(const cell::LinkEvent& seen, rt::Nanos last_request_at,
                                          const char* written_key, const char* what);
  /// Expects `seen` within one period of the host's last request unless delivery_held excuses
  /// it; returns that excuse ("" when judged) for the test to skip with at its end, after its
  /// other checks (judged at once: a later session rewrites valsim's figures).
  [[nodiscard]] std::string expect_seen_within_period(const cell::LinkEvent& seen,
                                                      rt::Nanos last_request_at,
                                                      const char* written_key, const char* what);
  static constexpr rt::Nanos kPromptRead = rt::kNanosPerMilli;

  [[nodiscard]] rt::Nanos period() const { return config_.timing.period; }

  TempDir dir_;
  cell::AlterSchedulerConfig config_;
  rt::SpscChannel<cell::MotionCommand> commands_{512};
  rt::SpscChannel<cell::MotionCompletion> completions_{512};
  rt::SpscChannel<cell::LinkEvent> events_{4096};
  rt::Mailbox<cell::LinkStatus> status_;
  StallWitness witness_;
  std::unique_ptr<val::ValsimProcess> valsim_;
  std::optional<val::SerialLine> alter_;
  std::optional<val::SupervisorTerminal> terminal_;
  std::unique_ptr<cell::AlterScheduler> sched_;
  std::vector<cell::LinkEvent> seen_events_;
  std::vector<cell::MotionCompletion> seen_completions_;
};

template <typename Pred>
cell::LinkStatus AlterLinkTest::wait_until(Pred done, int max_periods) {
  cell::LinkStatus s = status_.read();
  for (int i = 0; i < max_periods && !done(s); ++i) {
    (void)rt::real_clock().sleep_until(rt::real_clock().now() + period());
    drain();
    s = status_.read();
  }
  drain();
  return s;
}

// Skips (with the reason) a real-deadline test whose outcome the machine decided, not the code.
#define RAC_SKIP_IF_MACHINE_DELAYED(staged_late) \
  RAC_SKIP_WITH_REASON(machine_delay_beyond(staged_late))

// Skips with `reason` when it is not empty (the judges above return "" for "judge the code").
#define RAC_SKIP_WITH_REASON(reason)                      \
  do {                                                    \
    if (const std::string why = (reason); !why.empty()) { \
      GTEST_SKIP() << why;                                \
    }                                                     \
  } while (false)

}  // namespace rac::test
