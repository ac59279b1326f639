#pragma once
// The controller: the three loops of ARCHITECTURE.md wired through rt/core's channels.
//
//   [sampler thread]  8 kHz, SamplerThread over Sampler (JR3 data area)
//        │ telemetry ring → drain thread      capture feed → SteadyStateCapture (worker)
//   [NNC worker]      rac-nnc (rt/cell/nnc_worker): run_insertion() with SamplerSensorPort and
//        │            AlterMotionPort around the NncController
//        │ SpscChannel<MotionCommand> ▼        ▲ SpscChannel<MotionCompletion>
//   [ALTER thread]    AlterScheduler on the ALTER line (isolated core, highest priority)
//
// Beside them: the drain thread (not real-time) empties the telemetry ring and the link
// events, logs them (spdlog), turns new safety trips and link faults into fault records (the
// report's "faults") with their log lines (the event log, the console's `faults`).
//
// The controller runs on whatever CellLinks it is given: a simulated cell (cellsim's shared
// memory, ptys and lock-step clock) or the hardware (the JR3 PCI card, real ttys, the real
// clock). The code is the same; only the links differ.
//
// Threads: construct, start(), stop(), insert() and reset() from one control thread (the
// campaign runner or the console's job runner). status(), event_log() and fault_records() from
// any thread.
//
// A fault record's `injected` says whether the fault follows one this controller injected:
//  - a sensor_fault trip: an injected sensor freeze or saturation was sent since the last
//    sensor trip it was given to (each injection explains one trip);
//  - an ALTER-side trip or link fault (alter_abort, alter_near_misses, link_lost, val_estop,
//    late_reply, ...): an injected VAL fault sent in this ALTER session (VAL's faults last
//    one session) has reached its cycle, or an injected alter-stall window has begun in it;
//  - the injections themselves: true; every other cause (force limit, operator, envelope,
//    knowledge base): false, they are the cell's or the operator's own.
#include <sys/types.h>

#include <array>
#include <atomic>
#include <filesystem>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "io/jr3/data_area.hpp"
#include "io/val/serial_line.hpp"
#include "io/val/supervisor_terminal.hpp"
#include "nnc/controller.hpp"
#include "nnc/knowledge_base.hpp"
#include "rt/cell/alter/alter_scheduler.hpp"
#include "rt/cell/campaign/campaign_plan.hpp"
#include "rt/cell/campaign/campaign_report.hpp"
#include "rt/cell/campaign/fault_record.hpp"
#include "rt/cell/config/learning_profile_file.hpp"
#include "rt/cell/config/rac_config.hpp"
#include "rt/cell/controller/alter_motion_port.hpp"
#include "rt/cell/controller/sampler_sensor_port.hpp"
#include "rt/cell/controller/sampler_thread.hpp"
#include "rt/cell/faults/inject_spec.hpp"
#include "rt/cell/insertion/insertion_procedure.hpp"
#include "rt/cell/recording/recorder.hpp"
#include "rt/cell/safety/safety.hpp"
#include "rt/cell/sampler/sampler.hpp"
#include "rt/cell/sampler/steady_state_capture.hpp"
#include "rt/core/sim_clock.hpp"

namespace rac::cell {

class NncWorker;  // rt/cell/nnc_worker/nnc_worker.hpp

/// What the controller runs on.
struct CellLinks {
  rt::Clock* clock = nullptr;  // not owned; outlives the controller
  jr3::DataArea jr3;
  val::SerialLine alter;
  val::SerialLine supervisor;
  bool simulated = false;    // the supervisor line understands PARTS/PLACE/HOME
  pid_t simulator_pid = -1;  // the simulated cell's process (its threads are shown in status)
};

/// The RT set-up every thread got (for status and reports).
struct RtStatus {
  bool mlockall = false;
  rt::SetupReport sampler;
  rt::SetupReport alter;
  [[nodiscard]] bool sched_fifo() const { return sampler.realtime() && alter.realtime(); }
};

/// What a live view (the desk, rt/cell/desk) sees of the cell. Every call must return within
/// microseconds and never block on a peer: on_sample runs on the drain thread for every
/// telemetry sample (no allocation, no lock), on_event on whichever thread logs an event,
/// on_step and on_insertion on the control thread.
class CellObserver {
 public:
  virtual ~CellObserver() = default;
  virtual void on_sample(const WrenchSample& sample) noexcept = 0;
  virtual void on_event(const std::string& line) = 0;
  virtual void on_step(const StepView& step) = 0;
  virtual void on_insertion(const InsertionReport& report) = 0;
};

class CellController {
 public:
  /// Builds every part (allocates the rings, the network, the knowledge base).
  /// @throw ConfigError / SamplerConfigError / nnc::ParameterError on bad parameters.
  CellController(const RacConfig& config, CellProfile profile, const nnc::KnowledgeBase& kb,
                 CellLinks links, std::filesystem::path out_dir);
  CellController(const CellController&) = delete;
  CellController& operator=(const CellController&) = delete;
  ~CellController();

  /// Starts the sampler, the ALTER scheduler and the drain (RT set-up reported, never fatal).
  const RtStatus& start();
  void stop();

  /// One insertion, as the operator would run it: the scenario (simulation: parts and
  /// start offset), an ALTER session, the insertion procedure, the end of the session.
  InsertionReport insert(const InsertionPlan& plan, int index);
  /// On the simulated clock: makes the calling thread a lock-step participant for as long as
  /// the returned registration lives, so simulated time stands still while it works between
  /// insertions (a campaign holds one from its first insertion to its last, and comes out the
  /// same on a loaded machine). nullopt on the real clock or when it already is one.
  [[nodiscard]] std::optional<rt::SimClock::Registration> join_lockstep();

  /// The operator's reset: acknowledges the sensor's latches, lets a passing condition settle
  /// (up to 1 s), then clears each safety cause whose condition is gone. The operator's e-stop
  /// is cleared only with `acknowledge_estop` (the console's `acknowledge estop`).
  Safety::ResetResult reset(bool acknowledge_estop = false);
  /// Tares the sensor now (control thread). @return false on a sensor fault.
  bool bias_now();
  /// Run-time parameters (max_steps, end_depth_mm): read and change from any thread; a change
  /// applies from the next insertion. set_param returns "" or the reason it refused.
  [[nodiscard]] std::string get_param(const std::string& name) const;
  [[nodiscard]] std::string set_param(const std::string& name, double value);
  /// The learning state the next console insertion runs in (`learn`, `get learning` and the
  /// status line's learning= all read this one field). Any thread.
  [[nodiscard]] nnc::LearningState learning() const noexcept { return learning_.load(); }
  void set_learning(nnc::LearningState state) noexcept { learning_.store(state); }
  /// Runs a supervisor (VAL monitor) command and returns its reply.
  val::SupervisorReply supervisor(const std::string& command);

  /// Schedules a fault (grammar in inject_spec.hpp). Host-side kinds act here; VAL-side kinds
  /// go to the simulator's FAULT command, sensor-side kinds to cellsim's SENSOR command
  /// (simulation only), each when its cycle, step or insertion comes.
  /// @throw InjectSpecError when the kind cannot be injected on these links, or when it could
  ///        not be seen (a cycle that has passed, a drift before the first bias).
  void inject(const InjectSpec& spec);

  /// Loads a knowledge base file as the new PKB/EKB (the old one stays on error).
  void load_knowledge_base(const std::filesystem::path& file);
  void save_knowledge_base(const std::filesystem::path& file) const;
  /// Records the present steady pattern with `motion` as a primitive pair (teaching).
  void teach(nnc::Motion motion);

  /// Fills the report's loop, link and RT figures.
  void fill_figures(CampaignReport& report);
  /// One line for `status`: key=value pairs. Any thread: the control thread refreshes a
  /// snapshot after every step, so this never touches the running NNC.
  [[nodiscard]] std::string status_line() const;
  /// The latency summaries of the loops: sampler wake-up, ALTER turnaround and full cycle,
  /// NNC predict and retrain. Any thread.
  [[nodiscard]] std::string latency_line() const;
  /// What each thread got (CPU, policy, priority; rt/core/thread_placement.hpp), rac's own and
  /// the simulator's: "rac=name:cpu0/0:fifo80,... sim=cellsim-jr3:cpu0/0:fifo79,...". Any thread.
  [[nodiscard]] std::string threads_line() const;
  /// The newest sample the drain thread has taken from the telemetry ring (any thread; a copy
  /// under a lock, refreshed every drain pass of ~2 ms): the console's `wrench`.
  [[nodiscard]] WrenchSample latest_wrench() const;
  /// The event log, oldest first: every fault's detail line and the other events (start-up,
  /// planned faults, link counters, ALTER started/ended). The console's `faults`.
  [[nodiscard]] std::vector<std::string> event_log() const;
  /// The faults as records (report.json's "faults"), oldest first.
  [[nodiscard]] std::vector<FaultRecord> fault_records() const;
  /// Called (on the drain thread) for every new event line: the console's EVENT broadcast.
  void set_event_sink(std::function<void(const std::string&)> sink);
  /// The live view's tap (nullptr: none). Not owned; it must outlive its registration.
  void set_observer(CellObserver* observer) noexcept { observer_.store(observer); }
  /// Called on the drain thread whenever the sampler loop has advanced since its last pass (the
  /// systemd watchdog's keep-alive: it stops when the RT loop stalls). Set before start().
  void set_heartbeat(std::function<void()> beat) { heartbeat_ = std::move(beat); }

  Safety& safety() noexcept { return safety_; }
  /// The cell's clock (simulated or real): every safety trip is stamped on it.
  rt::Clock& clock() noexcept { return clock_; }
  nnc::NncController& nnc() noexcept { return *nnc_; }
  const CellProfile& profile() const noexcept { return profile_; }
  const RtStatus& rt_status() const noexcept { return rt_; }
  AlterScheduler& alter() noexcept { return *alter_; }
  /// The sampler stream's recorder (`rac run --record`, console `record`); the drain feeds it.
  Recorder& recorder() noexcept { return recorder_; }

 private:
  void drain_loop();
  void log_event(const std::string& line);
  /// Logs the record's detail and keeps the record; an unset insertion is the one running
  /// at the record's time.
  void record_fault(FaultRecord record);
  /// A fault that is not a trip or a link event, at the present time on the cell's clock.
  void record_fault(FaultRecordKind kind, std::string cause, std::string detail,
                    bool injected = false, std::optional<double> value = std::nullopt);
  /// The insertion that ran at `time` on the cell's clock (nullopt: none). events_mutex_ held.
  [[nodiscard]] std::optional<int> insertion_at(rt::Nanos time) const;
  /// Whether an ALTER-side fault at this point follows an injected one (see above).
  [[nodiscard]] bool alter_fault_injected() const;
  /// An injected VAL fault acting on campaign cycle `cycle` was sent this session.
  void note_val_fault(std::uint64_t cycle);
  void log_safety_trips();
  void log_link_event(const LinkEvent& event);
  /// An injection sent (`sent`) or refused, as a fault record.
  void record_injection(const InjectSpec& spec, bool sent, std::string detail);
  /// The insertion `index` begins or ends now on the cell's clock (for insertion_at).
  void open_insertion_span(int index);
  void close_insertion_span();
  InsertionReport insert_now(const InsertionPlan& plan, int index);
  bool start_alter_session(const InsertionPlan& plan);
  void end_alter_session();
  void before_step(int insertion, int step);
  void plan_val_faults();
  void forget_session_val_faults();
  /// VAL's last cycle of the present or last session (its STATUS), nullopt if it does not say.
  std::optional<std::uint64_t> val_session_cycle();
  void log_link_counters();
  /// Logs which limit a refused move would have broken and names it in the report's comment.
  void log_envelope_breach(const EnvelopeBreach& breach, InsertionReport& report);
  /// The planned faults of `insertion` at `step` (nullopt: the insertion-wide ones), removed.
  std::vector<InjectSpec> take_faults(int insertion, std::optional<int> step);
  /// Sends a step or insertion fault to its side (host, VAL or the JR3). Control thread.
  void fire_fault(const InjectSpec& spec);
  val::SupervisorReply supervisor_outside_lockstep(const std::string& command);
  WrenchSample settle_sensor_for_reset();
  void discard_unsent_motion();
  bool save_ekb(const nnc::KnowledgeBase& kb);
  void refresh_status();  // control thread

  RacConfig config_;
  CellProfile profile_;
  CellLinks links_;
  std::filesystem::path out_dir_;
  rt::Clock& clock_;
  Safety safety_;
  Sampler sampler_;
  SteadyStateCapture capture_;
  rt::SpscChannel<MotionCommand> commands_{64};
  rt::SpscChannel<MotionCompletion> completions_{64};
  rt::Mailbox<LinkStatus> link_status_;
  rt::SpscChannel<LinkEvent> link_events_{4096};
  std::unique_ptr<AlterScheduler> alter_;
  std::unique_ptr<SamplerThread> sampler_thread_;
  std::unique_ptr<val::SupervisorTerminal> supervisor_;
  std::unique_ptr<nnc::NncController> nnc_;
  std::unique_ptr<SamplerSensorPort> sensor_port_;
  std::unique_ptr<AlterMotionPort> motion_port_;
  RtStatus rt_;
  rt::ThreadSetup alter_setup_;        // to restart the ALTER thread (discard_unsent_motion)
  rt::LatencyHistogram predict_time_;  // worker thread writes, reports read after
  rt::LatencyHistogram retrain_time_;
  bool biased_before_ = false;
  std::string current_parts_;
  std::mutex step_faults_mutex_;         // console thread adds, control thread fires
  std::vector<InjectSpec> step_faults_;  // insertion/step-triggered faults, not yet fired
  struct PlannedValFault {
    InjectSpec spec;
    std::uint64_t val_cycle = 0;  // VAL's session cycle for it (0: unknown)
  };
  std::vector<PlannedValFault> session_val_faults_;  // sent to VAL this session (control thread)
  std::atomic<bool> insertions_run_{false};          // an insertion (and its bias) has run
  mutable std::mutex params_mutex_;
  InsertionConfig pending_insertion_;  // set_param writes, insert() copies at its start
  std::atomic<nnc::LearningState> learning_{nnc::LearningState::kOn};
  mutable std::mutex status_mutex_;
  std::string status_;  // snapshot for status_line()

  std::thread drain_;
  std::atomic<bool> drain_stop_{false};
  mutable std::mutex events_mutex_;  // the drain thread and readers (never an RT thread)
  std::vector<std::string> events_;
  std::vector<FaultRecord> fault_records_;
  struct InsertionSpan {
    int index = 0;  // 0: none
    rt::Nanos start = 0;
    std::optional<rt::Nanos> end;  // nullopt while it runs
  };
  std::array<InsertionSpan, 2> spans_{};  // the last insertion and the one before (events_mutex_)
  std::function<void(const std::string&)> event_sink_;
  mutable std::mutex trips_mutex_;  // the drain and the control thread log safety trips
  std::array<std::optional<rt::Nanos>, kSafetyCauseCount> trips_logged_{};
  std::atomic<std::uint64_t> sensor_faults_fired_{0};  // injected sensor faults (control thread)
  std::uint64_t sensor_faults_seen_ = 0;               // of them, attributed to a trip
  std::string last_sensor_fault_;                      // the last one's command
  // ALTER side (see above): the first campaign cycle an injected VAL fault sent this session
  // acts on (0: none); the session's first cycle; the alter-stall windows planned (first
  // cycle, count), under trips_mutex_.
  std::atomic<std::uint64_t> val_fault_cycle_{0};
  std::atomic<std::uint64_t> session_first_cycle_{1};
  std::vector<std::pair<std::uint64_t, std::uint64_t>> stall_windows_;
  std::uint64_t telemetry_samples_ = 0;  // drain thread
  mutable std::mutex wrench_mutex_;      // the drain thread writes, readers copy
  WrenchSample latest_drained_{};
  std::atomic<CellObserver*> observer_{nullptr};
  std::function<void()> heartbeat_;  // drain thread (set before start)
  [[nodiscard]] RecordingSetup recording_setup() const;
  Recorder recorder_{[this] { return recording_setup(); },  // fed by the drain thread
                     [this] { return sampler_.telemetry().drops(); }};
  std::unique_ptr<NncWorker> nnc_worker_;  // runs insert_now; last: stopped first
};

}  // namespace rac::cell
