#pragma once
// CellController's parts and their wiring (the pimpl; only rt/cell/controller/*.cpp include
// this). The work is split by concern over a few files:
//   cell_controller.cpp   construction, lifecycle (start/stop), insert, the public forwards
//   cell_session.cpp      one insertion: the ALTER session, its faults, the end of it
//   cell_operator.cpp     the operator's actions: reset, bias, inject, knowledge base, teach
//   cell_figures.cpp      what is read out: figures, status, latency, threads, parameters,
//                         the drain's pass (trips and link events into the event log)
#include <array>
#include <atomic>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

#include "rt/cell/controller/alter_motion_port.hpp"
#include "rt/cell/controller/cell_controller.hpp"
#include "rt/cell/controller/sampler_sensor_port.hpp"
#include "rt/cell/controller/sampler_thread.hpp"
#include "rt/cell/events/drain_thread.hpp"
#include "rt/cell/events/event_log.hpp"
#include "rt/cell/faults/fault_scheduler.hpp"
#include "rt/cell/nnc_worker/nnc_worker.hpp"
#include "rt/cell/sampler/sampler.hpp"
#include "rt/cell/sampler/steady_state_capture.hpp"

namespace rac::cell {

/// The sampler's rate on these links: 8 kHz on the real clock, sim_rate_hz in lock-step.
[[nodiscard]] double sampler_rate(const SensorConfig& s, const rt::Clock& clock);
/// The parts' configurations from rac.toml (cell_configs.cpp).
[[nodiscard]] SamplerConfig sampler_config(const SensorConfig& s, double rate_hz);
[[nodiscard]] CaptureConfig capture_config(const SensorConfig& s, double rate_hz);
[[nodiscard]] AlterSchedulerConfig alter_config(const AlterConfig& a, int baud);

/// The calling thread as a lock-step participant (CellController::join_lockstep).
[[nodiscard]] std::optional<rt::SimClock::Registration> lockstep_participant(rt::Clock& clock);

struct CellController::Impl {
  Impl(const RacConfig& config, CellProfile profile, const nnc::KnowledgeBase& kb, CellLinks links,
       std::filesystem::path out_dir);

  // cell_session.cpp
  InsertionReport insert_now(const InsertionPlan& plan, int index);
  InsertionReport refused(const InsertionPlan& plan, int index, std::string result,
                          std::string comment);
  InsertionContext insertion_context(const InsertionConfig& insertion);
  bool start_alter_session(const InsertionPlan& plan);
  void end_alter_session();
  void before_step(int insertion, int step);
  /// Sends a step or insertion fault to its side (the host, VAL or the JR3). Control thread.
  void fire_fault(const InjectSpec& spec);
  void plan_val_faults();
  void forget_session_val_faults();
  void record_injection(const InjectSpec& spec, bool sent, std::string detail);
  void discard_unsent_motion();
  bool save_ekb(const nnc::KnowledgeBase& kb);
  /// Logs which limit a refused move would have broken and names it in the report's comment.
  void log_envelope_breach(const EnvelopeBreach& breach, InsertionReport& report);
  void log_link_counters();

  // cell_operator.cpp
  WrenchSample settle_sensor_for_reset();

  // cell_figures.cpp
  void drain_pass();
  void log_safety_trips();
  void log_link_event(const LinkEvent& event);
  [[nodiscard]] bool alter_fault_injected() const;
  [[nodiscard]] RecordingSetup recording_setup() const;
  void refresh_status();  // control thread
  [[nodiscard]] CellObserver* observer() const noexcept { return events.observer(); }

  RacConfig config;
  CellProfile profile;
  CellLinks links;
  std::filesystem::path out_dir;
  rt::Clock& clock;
  EventLog events;
  Safety safety;
  Sampler sampler;
  SteadyStateCapture capture;
  rt::SpscChannel<MotionCommand> commands{64};
  rt::SpscChannel<MotionCompletion> completions{64};
  rt::Mailbox<LinkStatus> link_status;
  rt::SpscChannel<LinkEvent> link_events{4096};
  std::unique_ptr<AlterScheduler> alter;
  std::unique_ptr<SamplerThread> sampler_thread;
  std::unique_ptr<val::SupervisorTerminal> supervisor;
  std::unique_ptr<ScenarioPort> scenario;
  std::unique_ptr<nnc::NncController> nnc;
  std::unique_ptr<SamplerSensorPort> sensor_port;
  std::unique_ptr<AlterMotionPort> motion_port;
  FaultScheduler faults;
  RtStatus rt;
  rt::ThreadSetup alter_setup;        // to restart the ALTER thread (discard_unsent_motion)
  rt::LatencyHistogram predict_time;  // worker thread writes, reports read after
  rt::LatencyHistogram retrain_time;
  bool biased_before = false;
  std::atomic<bool> insertions_run{false};  // an insertion (and its bias) has run
  mutable std::mutex params_mutex;
  InsertionConfig pending_insertion;  // set_param writes, insert() copies at its start
  std::atomic<nnc::LearningState> learning{nnc::LearningState::kOn};
  mutable std::mutex status_mutex;
  CellStatus status;               // the snapshot part of status()
  mutable std::mutex trips_mutex;  // the drain and the control thread log safety trips
  std::array<std::optional<rt::Nanos>, kSafetyCauseCount> trips_logged{};
  Recorder recorder{[this] { return recording_setup(); },  // fed by the drain thread
                    [this] { return sampler.telemetry().drops(); }};
  DrainThread drain{sampler.telemetry(), events, recorder};
  std::unique_ptr<NncWorker> nnc_worker;  // runs insert_now; last: stopped first
};

}  // namespace rac::cell
