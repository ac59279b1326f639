#pragma once
// One insertion, one step at a time (BRIEF, "Every insertion"):
//
//   start(): the learning state to the NNC → bias in free space (drift reported) → the first
//            steady F/T
//   step(reading): stop checks (depth reached, safety, step limit) → [exploration | rule |
//            NNC] motion → one increment through the motion port → VAL's confirmation →
//            settle → steady F/T again → learning guards → pattern-motion selection → learn
//            (EKB saved at once, network retrained) or recall → error recovery (F >= F_limit)
//            and oscillation checks → the reading after the move, the next step's input
//   finish(): the report's figures
//
// run_insertion() (insertion_procedure.hpp) is the loop over it; a test drives it through fake
// ports (tests/cell/insertion/test_insertion_step.cpp). The step knows no thread, device or clock beyond
// its context: it waits only through the ports (the settle on the cell's clock, ALTER
// confirmations). It allocates (traces, report text), so it runs off the real-time threads.
#include <functional>
#include <optional>

#include "nnc/controller.hpp"
#include "rt/cell/config/learning_profile_file.hpp"
#include "rt/cell/config/rac_config.hpp"
#include "rt/cell/insertion/cell_ports.hpp"
#include "rt/cell/insertion/insertion_plan.hpp"
#include "rt/cell/insertion/insertion_report.hpp"
#include "rt/cell/insertion/insertion_result.hpp"
#include "rt/cell/insertion/motion_choice.hpp"
#include "rt/cell/insertion/oscillation_detector.hpp"
#include "rt/cell/safety/safety.hpp"
#include "rt/core/clock.hpp"
#include "rt/core/latency_histogram.hpp"

namespace rac::cell {

/// What an insertion reads of the configuration, copied when it starts (a parameter set
/// during an insertion applies from the next one).
struct InsertionSettings {
  InsertionConfig insertion;  // rac.toml's [insertion], the profile's values applied
  LearningGuards guards;
  ExplorationConfig exploration;
  nnc::MotionIncrements increments;
  double bias_drift_warn_lb = 0.25;  // rac.toml's [sensor]: a larger bias move is reported
};

/// The settings of `profile` over rac.toml's `insertion` and `sensor` sections.
[[nodiscard]] InsertionSettings insertion_settings(const InsertionConfig& insertion,
                                                   const SensorConfig& sensor,
                                                   const CellProfile& profile);

/// The cell's parts an insertion drives.
struct InsertionPorts {
  SensorPort& sensor;
  MotionPort& motion;
  ContactProbe* contact = nullptr;  // simulation only: the traces' contact column
};

/// One finished step as an observer sees it (the desk's live insertion view).
struct StepView {
  int insertion = 0;
  const StepTrace& trace;
  MotionSource source = MotionSource::kNnc;  // who chose the motion
  double depth_mm = 0;
  bool learnt = false;
  const nnc::KnowledgeBase& kb;
};

/// The caller's side of an insertion, every member optional.
struct InsertionHooks {
  /// Before every step with (insertion, step), 1-based: the fault-injection point.
  std::function<void(int, int)> before_step;
  /// After every accepted pattern, before the next motion: saves the EKB atomically.
  /// Returns false when the save failed (the step trips a knowledge base error).
  std::function<bool(const nnc::KnowledgeBase&)> save_ekb;
  /// After every step that moved and read (must return quickly: the insertion waits).
  std::function<void(const StepView&)> after_step;
  /// Per-call NNC timing (real time): predict, and retrain after a learnt pair.
  rt::LatencyHistogram* predict_time = nullptr;
  rt::LatencyHistogram* retrain_time = nullptr;
  /// Set once a first tare was made; later tares report how far the bias moved since.
  bool* tared_before = nullptr;
};

/// Everything one insertion needs from the cell. The references outlive the insertion.
struct InsertionContext {
  InsertionSettings settings;
  nnc::NncController& nnc;
  InsertionPorts ports;
  Safety& safety;
  const rt::Clock& clock;
  InsertionHooks hooks = {};
};

/// What one step decided: go on from `next`, or stop with `stop`.
struct StepDecision {
  /// The reading after this step's move: the next step's input (none: the insertion stops).
  std::optional<SteadyReading> next = std::nullopt;
  /// Set exactly when `next` is not: how the insertion ends.
  std::optional<InsertionResult> stop = std::nullopt;
  /// The motion made (none: the step stopped before moving).
  std::optional<nnc::Motion> motion = std::nullopt;
  MotionSource source = MotionSource::kNnc;  // who chose it
  bool learnt = false;                       // the step's pair joined the EKB
};

/// One insertion's state across its steps. Not thread-safe: the thread that runs the
/// insertion owns it. Not copyable (it refers to its context).
class InsertionStep {
 public:
  /// Insertion `index` (1-based) of `plan`, from wherever the scenario placed the peg.
  InsertionStep(InsertionContext& ctx, const InsertionPlan& plan, int index);
  InsertionStep(const InsertionStep&) = delete;
  InsertionStep& operator=(const InsertionStep&) = delete;

  /// The learning state to the NNC, the tare, the first steady reading.
  /// @return the first step's reading, or nullopt when the insertion cannot start (the
  ///         report says why: the tare failed, or no steady reading).
  [[nodiscard]] std::optional<SteadyReading> start();
  /// One step from the steady reading `before` (start()'s, or the previous decision's next).
  /// After a decision that stops, step() does nothing and returns the same stop.
  [[nodiscard]] StepDecision step(const SteadyReading& before);
  /// The report with its figures (depth, forces, NNC processing and insertion time, KB size,
  /// the motions learnt); an insertion that never started keeps only its result and comment.
  /// Call once, after the stop: the report is moved out.
  [[nodiscard]] InsertionReport finish();

  /// The report so far (result "stopped" until a stop).
  [[nodiscard]] const InsertionReport& report() const noexcept { return report_; }
  /// Steps begun so far (the step number before_step() was last called with).
  [[nodiscard]] int steps() const noexcept { return step_; }

 private:
  [[nodiscard]] std::optional<InsertionResult> check_limits();
  [[nodiscard]] StepDecision move_and_read(const SteadyReading& before, bool free_space);
  nnc::StepOutcome observe(const SteadyReading& before, const MotionChoice& choice,
                           const SteadyReading& after, const Pose& pose_before, bool free_space);
  [[nodiscard]] StepTrace trace_of(const SteadyReading& before, nnc::Motion motion,
                                   const SteadyReading& after) const;
  void learnt(const std::string& motion);
  void count_motion(const MotionChoice& choice);
  void note_bias(const Wrench& moved);
  void note_force(const SteadyReading& r);
  InsertionResult stop(InsertionResult result, const std::string& why = "");
  [[nodiscard]] double depth_mm() const;

  InsertionContext& ctx_;
  const InsertionSettings& settings_;
  InsertionPlan plan_;
  int index_;
  InsertionReport report_;
  MotionChooser chooser_;
  OscillationDetector oscillation_;
  std::optional<nnc::Motion> previous_lateral_;  // for the reversal guard
  std::optional<InsertionResult> result_;        // set by the stop
  bool started_ = false;
  int step_ = 0;
  Pose start_ = Pose::Zero();
  Pose pose_ = Pose::Zero();
  double force_sum_ = 0;
  int readings_ = 0;
  rt::Nanos t_start_ = 0;
  rt::Nanos processing_before_ = 0;
};

}  // namespace rac::cell
