#pragma once
// The ALTER scheduler: the pinned, highest-priority loop that replaces the original cell's
// slave PC. It answers every VAL II path request at once over an already-open serial line.
//
// Per request (all on the ALTER thread, no allocation, no lock, no logging):
//  1. "last applied" in the request confirms (or not) the command sent in the previous reply:
//     a confirmed command goes to the completion channel with the request's pose.
//  2. A new request gets the next motion command from the command channel (clamped to the
//     per-cycle limits), or a zero increment when none is pending or the safe state is on.
//     A repeated request (same seq as the last reply) gets the same reply bytes again, never
//     the next command: an increment is sent in exactly one reply cycle.
//  3. The reply is written, and the deadline monitor records the host turnaround (last
//     request byte read -> last reply byte written) against the host budget
//     (period - wire time of both messages, io/val/link_timing.hpp); the full cycle as VAL
//     sees it (turnaround + both wire times) goes to its own histogram.
//
// Safety: an abort, silence (no request for silence_timeout), a broken line, or two
// near-misses/misses in a row raise the fault flag; the fault, or set_safe_state(true),
// forces zero increments (cumulative mode) or holds the confirmed offset (non-cumulative).
// The cell pauses the NNC and tells the operator (LinkEvent channel). The fault stays until
// clear_fault(). After an abort or NOALTER the link restarts with a new handshake (the
// supervisor's EXECUTE): the scheduler waits for "ALTER starting" in every state. A command
// whose reply VAL did not apply before an abort is held and sent first after the restart;
// nothing is applied twice and nothing is lost. After a line break the line must be
// reopened (rebind_line) while the loop is stopped.
//
// Thread rules: step()/run() on the ALTER thread only (one thread). set_safe_state,
// clear_fault, fault(), safe_state(), counters: any thread. inject_faults(): one control
// thread (a Mailbox writer). monitor()/full_cycle(): readers per rt/core's rules.
#include <array>
#include <atomic>
#include <cstdint>
#include <optional>

#include "io/val/alter_messages.hpp"
#include "io/val/frame_codec.hpp"
#include "io/val/link_timing.hpp"
#include "io/val/serial_line.hpp"
#include "rt/cell/alter/alter_types.hpp"
#include "rt/core/deadline_monitor.hpp"
#include "rt/core/latency_histogram.hpp"
#include "rt/core/mailbox.hpp"
#include "rt/core/realtime_thread.hpp"
#include "rt/core/spsc_channel.hpp"

namespace rac::cell {

struct AlterSchedulerConfig {
  val::LinkTiming timing;           // period [ns] and ALTER baud (0: no wire time)
  double near_miss_fraction = 0.5;  // share of the host budget above which a reply is a near-miss
  double max_linear_step = 1.0;     // per-cycle limit on dx, dy, dz [mm]
  double max_angle_step = 0.5;      // per-cycle limit on drx, dry, drz [deg]
  /// No request for this long after the last one is silence [ns]; 0 = 2.5 periods. One lost
  /// request legitimately leaves a 2-period gap (VAL repeats it a period later), so the
  /// timeout must exceed 2 periods; 2.5 periods is 1.5 periods after the first missing
  /// request was due, which keeps detection within two periods of it. The command in flight
  /// stays unresolved through silence: a later abort, NOALTER or request settles it; a new
  /// handshake or a line break reports it kUnconfirmed.
  rt::Nanos silence_timeout = 0;
  rt::Nanos idle_wait = 20 * rt::kNanosPerMilli;  // run(): longest wait in one step [ns]
};

/// What one step() did.
enum class StepResult : std::uint8_t {
  kIdle,        // nothing arrived within the wait
  kHandled,     // bytes arrived and every complete message was handled
  kSilence,     // the silence timeout just expired (reported once)
  kLineBroken,  // the line hung up or failed
};

class AlterScheduler {
 public:
  /// Not RT (set-up). The line, clock and channels must outlive the scheduler.
  /// @param events  may be nullptr (no events)
  AlterScheduler(const AlterSchedulerConfig& config, val::SerialLine& line, rt::Clock& clock,
                 rt::SpscChannel<MotionCommand>& commands,
                 rt::SpscChannel<MotionCompletion>& completions, rt::Mailbox<LinkStatus>& status,
                 rt::SpscChannel<LinkEvent>* events);
  AlterScheduler(const AlterScheduler&) = delete;
  AlterScheduler& operator=(const AlterScheduler&) = delete;
  ~AlterScheduler();

  /// One cycle of the loop: waits up to `max_wait` [ns] (shortened to the silence deadline)
  /// for bytes and handles every complete message. ALTER thread. RT safe.
  StepResult step(rt::Nanos max_wait) noexcept;
  /// step() until `stop` is set. ALTER thread. RT safe after start.
  void run(const std::atomic<bool>& stop) noexcept;
  /// Starts run() on its own thread with `setup` (name, CPU, SCHED_FIFO priority). Not RT.
  /// @return the thread's set-up report (a failed SCHED_FIFO is reported, not fatal)
  rt::SetupReport start(const rt::ThreadSetup& setup);
  /// Stops and joins the thread started by start(). Not RT. Idempotent.
  void stop();
  /// Points the scheduler at a reopened line (after kLineBroken). Only while stopped.
  void rebind_line(val::SerialLine& line) noexcept;

  // ---- safety (any thread) ----
  /// External safe-state request (force limit, e-stop, ...): zero increments while on, the
  /// command in flight or queued is not sent.
  void set_safe_state(bool on) noexcept { external_safe_.store(on, std::memory_order_release); }
  /// External hold after the step (the operator's stop): a command already queued is still
  /// sent (the step in progress finishes); every reply without one is a zero increment marked
  /// as the safe state. The cell's motion port takes no new command meanwhile.
  void set_hold_after_step(bool on) noexcept {
    external_hold_.store(on, std::memory_order_release);
  }
  /// True while zero increments are forced (fault or external request).
  [[nodiscard]] bool safe_state() const noexcept;
  /// The fault flag: abort, silence, line break, or the deadline monitor's streak.
  [[nodiscard]] bool fault() const noexcept;
  /// VAL's abort code (val::AbortCode) behind the present fault, 0 when it was no abort.
  [[nodiscard]] std::uint8_t fault_abort_code() const noexcept {
    return fault_abort_.load(std::memory_order_acquire);
  }
  /// True when the present fault is the deadline monitor's near-miss streak. Stored before
  /// the fault flag, so a reader that saw fault() sees it (the safety table names the cause).
  [[nodiscard]] bool near_miss_fault() const noexcept {
    return near_miss_fault_.load(std::memory_order_acquire);
  }
  /// Operator reset: clears the fault flag and the monitor's streaks.
  void clear_fault() noexcept;
  /// Asks VAL to stop the program at once: the ALTER thread sends a host exception with
  /// `reason` at its next step (VAL answers with an abort carrying last_applied).
  void send_host_exception(val::HostExceptionReason reason) noexcept {
    pending_exception_.store(static_cast<std::uint8_t>(reason), std::memory_order_release);
  }

  // ---- host-side fault injection (one control thread) ----
  void inject_faults(const HostFaultPlan& plan) noexcept { faults_.publish(plan); }
  /// Stalls the reply by `stall` [ns] on `count` cycles from `first` (1-based answered count).
  void stall_replies(rt::Nanos stall, std::uint64_t first, std::uint32_t count) noexcept;
  /// Adds a stall window beside those planned (a passed one's place is reused).
  /// @return false when HostFaultPlan::kMaxStalls windows are still to come
  [[nodiscard]] bool add_stall(rt::Nanos stall, std::uint64_t first, std::uint32_t count) noexcept;

  // ---- figures (any thread unless noted) ----
  [[nodiscard]] std::uint64_t cycles_answered() const noexcept {
    return answered_.load(std::memory_order_acquire);
  }
  /// Waits of this thread that woke more than kOwnStall late (its CPU stalled). Any thread.
  [[nodiscard]] std::uint64_t own_stalls() const noexcept {
    return own_stalls_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] rt::Nanos host_budget() const noexcept {
    return config_.timing.nominal_host_budget();
  }
  [[nodiscard]] const AlterSchedulerConfig& config() const noexcept { return config_; }
  /// Turnaround classification: met / near-miss / late, worst ten. One reader thread.
  [[nodiscard]] rt::DeadlineMonitor& monitor() noexcept { return monitor_; }
  /// Full cycle as VAL sees it: turnaround + W(request) + W(reply) [ns].
  [[nodiscard]] const rt::LatencyHistogram& full_cycle() const noexcept { return full_cycle_; }
  [[nodiscard]] std::uint64_t repeated() const noexcept {
    return repeated_.load(std::memory_order_relaxed);
  }
  [[nodiscard]] std::uint64_t aborted() const noexcept {
    return aborts_.load(std::memory_order_relaxed);
  }

 private:
  struct InFlight {
    MotionCommand command;
    val::Increment sent;
    bool clamped = false;
    std::uint8_t wire_seq = 0;
    std::uint64_t request_seq = 0;
  };

  void handle_frame(std::span<const std::uint8_t> data, rt::Nanos t_read) noexcept;
  void handle_start(const val::AlterStart& m, rt::Nanos t) noexcept;
  void handle_request(const val::PathRequest& m, std::size_t request_bytes,
                      rt::Nanos t_read) noexcept;
  void handle_end(std::uint8_t last_applied, const val::Pose& pose, rt::Nanos t) noexcept;
  void prepare_reply(const val::PathRequest& m) noexcept;
  void send_reply(std::size_t request_bytes, rt::Nanos t_read) noexcept;
  void resolve_in_flight(std::uint8_t last_applied, const val::Pose& pose, rt::Nanos t) noexcept;
  void finish_unconfirmed(rt::Nanos t) noexcept;
  void enter_fault(LinkState state, LinkEventKind kind, std::uint32_t code, rt::Nanos t) noexcept;
  val::Increment clamp(const val::Increment& in, bool& clamped) const noexcept;
  void emit(LinkEventKind kind, rt::Nanos t, std::uint64_t seq, std::uint32_t code,
            rt::Nanos value = 0) noexcept;
  void publish() noexcept;

  AlterSchedulerConfig config_;
  val::SerialLine* line_;
  rt::Clock& clock_;
  rt::SpscChannel<MotionCommand>& commands_;
  rt::SpscChannel<MotionCompletion>& completions_;
  rt::Mailbox<LinkStatus>& status_box_;
  rt::SpscChannel<LinkEvent>* events_;
  rt::Mailbox<HostFaultPlan> faults_;
  HostFaultPlan planned_;  // the control thread's copy of what faults_ holds
  rt::DeadlineMonitor monitor_;
  rt::LatencyHistogram full_cycle_;

  std::atomic<bool> external_safe_{false};
  std::atomic<bool> external_hold_{false};
  std::atomic<bool> fault_{false};
  std::atomic<std::uint8_t> fault_abort_{0};  // val::AbortCode of the fault's abort, 0: none
  std::atomic<bool> near_miss_fault_{false};  // the fault is a near-miss streak
  std::atomic<std::uint64_t> answered_{0};
  rt::Nanos last_turnaround_ = 0;  // the last reply's turnaround (ALTER thread) [ns]
  // This thread's own oversleep since the last request (its CPU stalled): not VAL's silence.
  static constexpr rt::Nanos kOwnStall = 2 * rt::kNanosPerMilli;
  rt::Nanos own_stall_ = 0;
  std::atomic<std::uint64_t> own_stalls_{0};
  std::atomic<std::uint64_t> repeated_{0};
  std::atomic<std::uint64_t> aborts_{0};
  std::atomic<bool> stop_{false};
  std::atomic<std::uint8_t> pending_exception_{0};  // val::HostExceptionReason, 0 = none
  rt::RtThread thread_;

  // ALTER thread only
  val::FrameDecoder decoder_;
  std::array<std::uint8_t, 256> rx_buf_{};
  std::array<std::uint8_t, val::kMaxFramedMessage> reply_frame_{};
  std::size_t reply_size_ = 0;
  bool have_reply_ = false;            // reply_frame_ answers the session's last request
  std::uint8_t reply_seq_ = 0;         // wire seq reply_frame_ answers
  std::optional<InFlight> in_flight_;  // sent, not yet confirmed
  std::optional<MotionCommand> held_;  // not applied before an abort: sent first after restart
  val::Increment total_offset_;        // non-cumulative: the confirmed total offset
  std::uint64_t request_counter_ = 0;
  bool silence_reported_ = false;
  LinkStatus status_;
};

}  // namespace rac::cell
