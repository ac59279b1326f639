#pragma once
// The simulated VAL II controller: the robot side of the ALTER line and the supervisor line.
//
// It behaves as BRIEF.md says VAL II does. EXECUTE of an ALTER program sends "ALTER
// starting" and waits for the host's acknowledgement (none within ack_timeout: the program
// stops with an error). Then every period VAL sends a path request, applies each reply that
// is complete at VAL by t0 + period to its arm, repeats the request once after a late (or
// missing, or rejected) reply, and aborts with "reply timeout" after a second consecutive
// one. ABORT, a fault, or the end of the program's cycle count ends ALTER (abort message or
// NOALTER).
//
// Two ways to drive it, one cycle at a time:
//  - kRealTime (valsim's own loop): run_cycle() sleeps on the real clock until the cycle
//    start t0, writes the request byte by byte as each would arrive at `baud` (10 bits per
//    byte), and times the reply with the same wire model: byte i of the reply arrives at
//    max(read time, arrival of byte i-1) + byte time. Times are VAL's own: a clock that stops
//    whenever VAL itself could not run (a wait woken after its own timer was due, a wake-up
//    that waited for a CPU - its run delay, rt/core/run_delay.hpp - or a gap in its own
//    steps). A reply on time only thanks to that is counted as simulator lag
//    (ValStats::sim_lag), never charged to the host. A reply late even so is logged with its delay
//    beyond the wire time (the host's turnaround plus the transport's delivery; the host reports
//    its own turnaround).
//  - kLockStep (embedded in the simulated cell, which owns a SimClock): the caller calls
//    run_cycle() at each ALTER cycle start; t0 = clock.now(). The request is written at once;
//    the reply is awaited in real time for as long as the host lives (the peer-alive check,
//    set_peer_alive(), every lockstep_liveness_poll): a host that is slow in real time is
//    waited for, one that is gone is not. Its simulated arrival is t0 + W(request) +
//    W(reply): the host's real turnaround is not charged, so a simulated campaign does not
//    depend on the machine's load (deadline faults are tested on the real clock). The ALTER
//    handshake likewise waits for the acknowledgement while the host lives (ack_timeout is
//    real-time VAL's rule only). The caller then advances simulated time to the next cycle
//    start.
//
// Thread rule: one thread drives a ValSimulator (not thread safe). Not a real-time component
// of the host: it may allocate (replies, history); its timing-critical path (pacing the
// request, reading the reply) makes no allocation.
#include <array>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "io/val/alter_messages.hpp"
#include "io/val/frame_codec.hpp"
#include "io/val/link_timing.hpp"
#include "io/val/serial_line.hpp"
#include "io/val/sim/arm_model.hpp"
#include "io/val/sim/fault_plan.hpp"
#include "rt/core/clock.hpp"
#include "rt/core/run_delay.hpp"

namespace rac::val {

enum class TimingMode : std::uint8_t { kRealTime, kLockStep };

struct ValSimConfig {
  LinkTiming alter;                                  // period [ns], baud (0: no wire time)
  rt::Nanos ack_timeout = 500 * rt::kNanosPerMilli;  // ALTER handshake, kRealTime [ns]
  rt::Nanos lockstep_liveness_poll = 100 * rt::kNanosPerMilli;  // kLockStep: how often a wait
                                                                // asks whether the host lives
  double max_linear_step = 10.0;  // VAL's limit per reply [mm]; beyond: abort "value out of range"
  double max_angle_step = 5.0;    // [deg]
  Pose home;                      // the default arm's start pose
  bool never_abort = false;       // stress runs: count late replies, repeat, but never abort
};

/// Counters since the simulator started (all sessions).
struct ValStats {
  std::uint64_t sessions = 0;  // successful ALTER handshakes
  std::uint64_t cycles = 0;    // ALTER cycles run (requests due, sent or not)
  std::uint64_t requests = 0;  // requests written (new + repeated)
  std::uint64_t repeats = 0;   // repeated requests written
  std::uint64_t applied = 0;   // replies applied
  std::uint64_t late = 0;      // cycles whose reply was late or missing
  std::uint64_t aborts = 0;
  std::uint64_t noalters = 0;
  std::uint64_t stale_replies = 0;  // replies for another request or after the deadline
  std::uint64_t bad_messages = 0;   // frames whose data failed parse_message
  std::uint64_t host_exceptions = 0;
  std::uint64_t late_starts = 0;  // cycles the simulator began > period/10 late (its own lag)
  // Fair witness (kRealTime): a reply that was ready while VAL's own thread waited for a CPU
  // is timed from when it woke VAL, not from when VAL got round to reading it.
  std::uint64_t sim_lag = 0;     // cycles on time only because VAL's own lateness was not charged
  rt::Nanos sim_lag_max = 0;     // VAL's largest wake-up lateness on a reply [ns]
  rt::Nanos late_delay_max = 0;  // a late reply's largest delay beyond wire time [ns]:
                                 // the host's turnaround plus the transport's delivery
  FrameStats rx;                 // the decoder of host -> VAL bytes
  std::optional<AbortCode> last_abort;
  rt::Nanos abort_written = 0;  // real clock when the last abort's last byte was written [ns]:
                                // the host's reading of it, less this, is the transport's hold
  rt::Nanos line_closed = 0;    // real clock when a break@N closed the ALTER line [ns]: the
                                // host's seeing the hang-up, less this, is the transport's hold
};

/// Timing of the last cycle, relative to its start t0 [ns] (-1: did not happen).
struct CycleTiming {
  rt::Nanos request_written = -1;  // the request's last byte written
  rt::Nanos reply_read = -1;       // the reply's last byte read
  rt::Nanos reply_arrival = -1;    // the reply's modelled arrival at VAL
  rt::Nanos deadline = -1;
  rt::Nanos own_lag = 0;              // VAL's own wake-up lateness on the reply (not charged) [ns]
  rt::Nanos beyond_wire = -1;         // reply arrival - request end - reply wire time [ns]
  rt::Nanos missed_reply_delay = -1;  // a reply missed earlier that came now: its delay
                                      // beyond the wire time after its first request [ns]
};

/// One applied reply, in order (the motion history tests check for duplicates and gaps).
struct AppliedReply {
  std::uint64_t session = 0;
  std::uint64_t cycle = 0;
  std::uint8_t seq = 0;
  std::uint8_t flags = 0;
  Increment values;
};

/// What one run_cycle() did.
enum class CycleResult : std::uint8_t {
  kIdle,        // no ALTER session (nothing sent)
  kApplied,     // the reply arrived in time and was applied
  kLate,        // late or missing reply: the request will be repeated
  kSilent,      // no request sent (silent fault)
  kAborted,     // VAL aborted the link (see ValStats::last_abort)
  kEnded,       // NOALTER: the program's cycles are done
  kLineBroken,  // the ALTER line was closed (break fault): the session ended without a message
};

class ValSimulator {
 public:
  /// Extra supervisor commands (the cell adds PARTS, PLACE, HOME): called with the upper-cased
  /// verb and the rest of the line; return the reply lines, or nullopt to fall through.
  using CommandHook = std::function<std::optional<std::vector<std::string>>(std::string_view verb,
                                                                            std::string_view args)>;

  /// @param alter       the robot side of the ALTER line (e.g. a pty master)
  /// @param supervisor  the robot side of the supervisor line (e.g. a pty master)
  /// @param clock       real clock (kRealTime) or the cell's SimClock (kLockStep)
  ValSimulator(ValSimConfig config, SerialLine alter, SerialLine supervisor, rt::Clock& clock,
               TimingMode mode);
  ValSimulator(const ValSimulator&) = delete;
  ValSimulator& operator=(const ValSimulator&) = delete;
  ~ValSimulator();

  /// Replaces the arm (not owned; must outlive the simulator). nullptr restores the default.
  void set_arm(ArmModel* arm) noexcept;
  void set_command_hook(CommandHook hook) { hook_ = std::move(hook); }
  /// kLockStep: whether the host is still there (cellsim: its parent process). Waits for the
  /// host's reply or acknowledgement end only when it returns false. Default: always alive.
  void set_peer_alive(std::function<bool()> alive) { peer_alive_ = std::move(alive); }
  /// A control input (valsim's stdin): its lines run like supervisor commands; replies go to
  /// `out_fd`. -1 disables.
  void set_control(int in_fd, int out_fd) noexcept;

  /// Runs one monitor command line and returns its reply lines ('*' lines are errors).
  /// EXECUTE of an ALTER program blocks for the handshake (at most ack_timeout).
  std::vector<std::string> execute(std::string_view line);
  /// Reads the supervisor line and the control input for up to `wait` [ns, real time] and
  /// answers each complete command line. Also drains stray ALTER bytes while no session runs.
  void service(rt::Nanos wait);

  /// True while an ALTER session runs (run_cycle() then does a cycle).
  [[nodiscard]] bool alter_active() const noexcept { return active_; }
  /// Start of the next ALTER cycle [ns on the clock] (kRealTime).
  [[nodiscard]] rt::Nanos next_cycle_start() const noexcept { return next_t0_; }
  /// One ALTER cycle (see the class comment). kIdle at once when no session runs.
  CycleResult run_cycle();

  /// Adds a fault (see fault_plan.hpp); also reachable as the "FAULT <spec>" command.
  void add_fault(const Fault& f) { faults_.add(f); }
  [[nodiscard]] const ValStats& stats() const noexcept { return stats_; }
  [[nodiscard]] const std::vector<AppliedReply>& history() const noexcept { return history_; }
  /// Timing of the last run_cycle() (for diagnosing late cycles).
  [[nodiscard]] const CycleTiming& last_cycle_timing() const noexcept { return timing_; }
  [[nodiscard]] Pose pose() const;
  [[nodiscard]] const ValSimConfig& config() const noexcept { return config_; }
  /// "STATUS ..." key=value line (also the STATUS command's last line).
  [[nodiscard]] std::string status_line() const;
  /// True once QUIT was received (valsim's loop ends).
  [[nodiscard]] bool quit_requested() const noexcept { return quit_; }

 private:
  std::vector<std::string> run_command(std::string_view verb, std::string_view args);
  std::vector<std::string> execute_program(std::string_view args);
  std::vector<std::string> abort_program();
  bool handshake(AlterMode mode);
  void send_request(rt::Nanos t0);
  void drop_replies_before_request_end();
  void write_junk(std::uint64_t cycle);
  bool await_reply(rt::Nanos t0, rt::Nanos deadline, PathReply& reply);
  bool await_reply_real(rt::Nanos t0, rt::Nanos deadline, PathReply& reply);
  void feed_alter_bytes(std::span<const std::uint8_t> bytes, rt::Nanos read_time, PathReply* reply,
                        rt::Nanos* arrival);
  CycleResult finish_cycle(bool on_time, const PathReply& reply);
  CycleResult end_session(std::optional<AbortCode> abort);
  void service_line(SerialLine& line, std::string& pending, int out_fd);
  void poll_inputs(rt::Nanos wait);
  bool poll_until(rt::Nanos real_deadline, bool want_alter);
  void send_message(const Message& m);

  ValSimConfig config_;
  SerialLine alter_;
  SerialLine supervisor_;
  rt::Clock& clock_;
  TimingMode mode_;
  PoseIntegrator default_arm_;
  ArmModel* arm_;
  CommandHook hook_;
  std::function<bool()> peer_alive_ = [] { return true; };
  FaultPlan faults_;
  FrameDecoder decoder_;
  ValStats stats_;
  std::vector<AppliedReply> history_;
  int control_in_ = -1;
  int control_out_ = -1;
  std::string supervisor_pending_;
  std::string control_pending_;
  bool calibrated_ = false;
  bool quit_ = false;
  int speed_ = 100;
  // ALTER session state
  bool active_ = false;
  AlterMode mode_alter_;
  std::string program_;
  std::uint64_t cycle_ = 0;        // session cycle of the last run_cycle
  std::uint64_t cycle_limit_ = 0;  // 0: until ABORT
  std::uint8_t seq_ = 1;
  std::uint8_t last_applied_ = 0;
  bool repeat_ = false;
  int late_streak_ = 0;
  bool last_bad_ = false;
  Increment last_offset_;  // non-cumulative: the offset applied last
  rt::Nanos next_t0_ = 0;
  rt::Nanos last_arrival_ = 0;              // wire model: arrival of the last host byte [clock ns]
  std::size_t reply_frame_bytes_ = 0;       // bytes of the frame being received
  std::size_t reply_frame_bytes_seen_ = 0;  // bytes of the last accepted reply frame
  CycleTiming timing_;
  std::optional<rt::RunDelayProbe> run_delay_;  // of the thread that drives cycles (kRealTime)
  rt::Nanos reply_lag_ = 0;                     // own lateness on the read that completed a reply
  bool request_intact_ = true;                  // this cycle's request reached the line whole
  rt::Nanos missed_since_ = -1;  // own-time end of the first request still unanswered (late)
  rt::Nanos request_done_ = 0;   // clock time the request's last byte was written
  std::size_t last_request_bytes_ = kNominalRequestFrame;
  std::uint64_t junk_seed_ = 0x2545F4914F6CDD1DULL;
};

}  // namespace rac::val
