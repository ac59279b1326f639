#pragma once
// One insertion, as the cell's procedure runs it (BRIEF, "Every insertion"):
//
//   bias in free space (drift reported) → steady F/T → [exploration | rule | NNC] motion →
//   one increment through ALTER → VAL's confirmation → settle → steady F/T again →
//   pattern-motion selection → learn (EKB saved at once, network retrained) or recall →
//   repeat until the tip is end_depth_mm below the top face, or a stop condition:
//   safety (force limit, sensor fault, ALTER abort, operator stop), an error-recovery
//   decision (F >= F_limit), an oscillation, or the step limit (timeout).
//
// The procedure runs on the NNC worker thread (not hard real-time); it waits only through the
// ports (settle on the cell's clock, ALTER confirmations). It allocates (traces), which is
// fine off the real-time threads.
#include <functional>
#include <string_view>

#include "nnc/controller.hpp"
#include "rt/cell/config/learning_profile_file.hpp"
#include "rt/cell/config/rac_config.hpp"
#include "rt/cell/insertion/cell_ports.hpp"
#include "rt/cell/insertion/exploration.hpp"
#include "rt/cell/insertion/insertion_plan.hpp"
#include "rt/cell/insertion/insertion_report.hpp"
#include "rt/cell/safety/safety.hpp"
#include "rt/core/clock.hpp"
#include "rt/core/latency_histogram.hpp"

namespace rac::cell {

/// One finished step as an observer sees it (the desk's live insertion view).
struct StepView {
  int insertion = 0;
  const StepTrace& trace;
  std::string_view source;  // who chose the motion: nnc, rule, explore, twist, ...
  double depth_mm = 0;
  bool learnt = false;
  const nnc::KnowledgeBase& kb;
};

struct ProcedureContext {
  const InsertionConfig& insertion;
  const SensorConfig& sensor;
  const CellProfile& profile;
  nnc::NncController& nnc;
  SensorPort& sensor_port;
  MotionPort& motion_port;
  Safety& safety;
  const rt::Clock& clock;
  ContactProbe* contact = nullptr;  // simulation only
  /// Called before every step with (insertion, step), 1-based: the fault-injection hook.
  std::function<void(int, int)> before_step;
  /// Called after every accepted pattern, before the next motion: saves the EKB atomically.
  /// Returns false when the save failed (a knowledge base error stops the cell).
  std::function<bool(const nnc::KnowledgeBase&)> save_ekb;
  /// Set once a first tare was made; later tares report how far the bias moved since.
  bool* biased_before = nullptr;
  /// Per-call NNC timing (real time), when given: predict, and retrain after a learnt pair.
  rt::LatencyHistogram* predict_time = nullptr;
  rt::LatencyHistogram* retrain_time = nullptr;
  /// Called after every step, when given (must return quickly: the insertion waits).
  std::function<void(const StepView&)> after_step = {};
};

/// Runs insertion `index` (1-based) of `plan` from wherever the scenario placed the peg.
InsertionReport run_insertion(ProcedureContext& ctx, const InsertionPlan& plan, int index);

/// The report's result for the safety cause that stopped an insertion.
std::string result_for(const Safety& safety);

}  // namespace rac::cell
