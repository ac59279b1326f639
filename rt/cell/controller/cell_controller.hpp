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
// Beside them: the drain thread (rt/cell/events/drain_thread.hpp, not real-time) empties the
// telemetry ring and the link events and turns new safety trips and link faults into fault
// records in the event log (rt/cell/events/event_log.hpp: the report's "faults", the console's
// `faults`). Planned faults are the fault scheduler's (rt/cell/faults/fault_scheduler.hpp);
// what only a simulated cell can do (parts, place, home, VAL and JR3 faults) goes through the
// links' scenario port (scenario_port.hpp). The parts are built in cell_impl.hpp (pimpl).
//
// The controller runs on whatever CellLinks it is given: a simulated cell (cellsim's shared
// memory, ptys, lock-step clock and its scenario port) or the hardware (the JR3 PCI card, real
// ttys, the real clock, a scenario port that refuses). The code is the same; only the links
// differ. A test may give it any links: a data area in its own memory, socket pairs, a fake
// scenario port.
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

#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "io/jr3/data_area.hpp"
#include "io/val/serial_line.hpp"
#include "io/val/supervisor_terminal.hpp"
#include "nnc/controller.hpp"
#include "nnc/knowledge_base.hpp"
#include "rt/cell/alter/alter_scheduler.hpp"
#include "rt/cell/config/learning_profile_file.hpp"
#include "rt/cell/config/rac_config.hpp"
#include "rt/cell/controller/scenario_port.hpp"
#include "rt/cell/events/cell_observer.hpp"
#include "rt/cell/faults/inject_spec.hpp"
#include "rt/cell/insertion/insertion_plan.hpp"
#include "rt/cell/insertion/insertion_report.hpp"
#include "rt/cell/recording/recorder.hpp"
#include "rt/cell/report/fault_record.hpp"
#include "rt/cell/report/loop_figures.hpp"
#include "rt/cell/safety/safety.hpp"
#include "rt/cell/sampler/wrench_sample.hpp"
#include "rt/core/sim_clock.hpp"
#include "rt/core/thread_placement.hpp"

namespace rac::cell {

/// What the controller runs on: its ports.
struct CellLinks {
  rt::Clock* clock = nullptr;  // not owned; outlives the controller
  jr3::DataArea jr3;
  val::SerialLine alter;
  val::SerialLine supervisor;
  /// Builds the scenario port over the supervisor line; empty: hardware_scenario().
  ScenarioFactory scenario;
  pid_t simulator_pid = -1;  // the simulated cell's process (its threads are shown in status)
};

/// What the console's `status` shows (rt/cell/console/console_status_text.hpp makes the line).
struct CellStatus {
  // A snapshot the control thread refreshes after every step and insertion (so reading it
  // never touches the running NNC).
  rt::ClockKind clock = rt::ClockKind::kReal;
  std::string profile;
  std::size_t kb_pairs = 0, learnt_pairs = 0;
  std::uint32_t insertion = 0, steps = 0, new_patterns = 0;
  bool sched_fifo = false, mlockall = false, rt_fallback = false;
  // Live.
  nnc::LearningState learning = nnc::LearningState::kOn;
  std::string safety;  // Safety::describe_active()
  std::uint64_t alter_cycles = 0, repeated = 0, aborts = 0;
};

/// The loops' latency summaries (the console's `latency`); the sampler's only once it ran.
struct CellLatency {
  std::optional<rt::LatencySummary> sampler_wakeup, sampler_work;
  rt::LatencySummary alter_turnaround, alter_full_cycle;
  std::uint64_t deadline_met = 0, near_misses = 0, late = 0;
  rt::LatencySummary predict, retrain;
};

/// The RT set-up every thread got (for status and reports).
struct RtStatus {
  bool mlockall = false;
  rt::SetupReport sampler;
  rt::SetupReport alter;
  [[nodiscard]] bool sched_fifo() const { return sampler.realtime() && alter.realtime(); }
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
  /// Stops them. Idempotent.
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
  /// The insertion's run-time parameters (the console's get/set: rt/cell/app/
  /// console_params_text.hpp): read and change from any thread; a change applies from the next
  /// insertion. `change` runs under the parameters' lock.
  [[nodiscard]] InsertionConfig insertion_params() const;
  void update_insertion_params(const std::function<void(InsertionConfig&)>& change);
  /// The learning state the next console insertion runs in (`learn`, `get learning` and the
  /// status line's learning= all read this one field). Any thread.
  [[nodiscard]] nnc::LearningState learning() const noexcept;
  void set_learning(nnc::LearningState state) noexcept;
  /// Runs a supervisor (VAL monitor) command and returns its reply.
  val::SupervisorReply supervisor(const std::string& command);
  /// What only a simulated cell can do (parts, place, home, VAL and JR3 faults); the
  /// hardware's port refuses with the reason.
  ScenarioPort& scenario() noexcept;

  /// Schedules a fault (grammar in inject_spec.hpp). Host-side kinds act here; VAL-side and
  /// sensor-side kinds go through the scenario port, each when its cycle, step or insertion
  /// comes. @throw InjectSpecError when the kind cannot be injected on these links, or when it
  /// could not be seen (a cycle that has passed, a drift before the first bias).
  void inject(const InjectSpec& spec);

  /// Loads a knowledge base file as the new PKB/EKB (the old one stays on error).
  void load_knowledge_base(const std::filesystem::path& file);
  void save_knowledge_base(const std::filesystem::path& file) const;
  /// Records the present steady pattern with `motion` as a primitive pair (teaching).
  void teach(nnc::Motion motion);

  /// The report's loop, link and RT figures and its fault records
  /// (rt/cell/campaign/cell_figures.hpp copies them into a campaign's report).
  [[nodiscard]] CellFigures figures() const;
  /// The state `status` shows (its text: rt/cell/console/console_status_text.hpp). Any thread.
  [[nodiscard]] CellStatus status() const;
  /// The loops' latency summaries (`latency`). Any thread.
  [[nodiscard]] CellLatency latency() const;
  /// The simulated cell's process (its threads are shown in status), -1 on the hardware.
  [[nodiscard]] pid_t simulator_pid() const noexcept;
  /// The newest sample the drain thread has taken from the telemetry ring (any thread; a copy
  /// under a lock, refreshed every drain pass of ~2 ms): the console's `wrench`.
  [[nodiscard]] WrenchSample latest_wrench() const;
  /// The event log, oldest first: every fault's detail line and the other events (start-up,
  /// planned faults, link counters, ALTER started/ended). The console's `faults`.
  [[nodiscard]] std::vector<std::string> event_log() const;
  /// The faults as records (report.json's "faults"), oldest first.
  [[nodiscard]] std::vector<FaultRecord> fault_records() const;
  /// Called for every new event line: the console's EVENT broadcast.
  void set_event_sink(std::function<void(const std::string&)> sink);
  /// The live view's tap (nullptr: none). Not owned; it must outlive its registration.
  void set_observer(CellObserver* observer) noexcept;
  /// Called on the drain thread whenever the sampler loop has advanced since its last pass (the
  /// systemd watchdog's keep-alive: it stops when the RT loop stalls). Set before start().
  void set_heartbeat(std::function<void()> beat);

  Safety& safety() noexcept;
  /// The cell's clock (simulated or real): every safety trip is stamped on it.
  rt::Clock& clock() noexcept;
  nnc::NncController& nnc() noexcept;
  const CellProfile& profile() const noexcept;
  const RtStatus& rt_status() const noexcept;
  AlterScheduler& alter() noexcept;
  /// The sampler stream's recorder (`rac run --record`, console `record`); the drain feeds it.
  Recorder& recorder() noexcept;

  struct Impl;  // cell_impl.hpp

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace rac::cell
