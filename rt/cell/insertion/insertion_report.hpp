#pragma once
// What one insertion reports: the row of the original cell's table and the trace of every
// step. These are the report's records, in the words report.json uses (its schema:
// docs/report.schema.json): the campaign report (campaign/campaign_report.hpp) is a list of
// them plus the loops' figures. The insertion's own types: rt/cell/insertion writes them
// without knowing the campaign.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "rt/cell/insertion/insertion_plan.hpp"
#include "rt/cell/sampler/steady_state_capture.hpp"

namespace rac::cell {

/// One step of an insertion, for the per-insertion trace CSV and plots.
struct StepTrace {
  int step = 0;
  double time_s = 0;
  std::string motion;              // "X+", ... or "none"
  std::array<double, 6> before{};  // steady wrench before the move [lb, lb·in]
  std::array<double, 6> after{};   // steady wrench after the move
  double f_before = 0;
  double f_after = 0;
  std::string decision;  // learn | recall | error | explore | none
  std::string reason;
  std::array<double, 6> pose{};  // pose VAL reports after the move [mm, deg]
  std::string contact_state;     // simulated cell only
};

struct InsertionReport {
  int index = 0;
  std::string parts;
  std::array<double, 3> offset{};
  std::string learning;  // nnc::to_string(LearningState): ON | OFF | START | STOP
  std::string envelope;  // random campaigns
  int new_patterns = 0;
  std::vector<std::string> learnt_motions;
  int alignment_motions = 0;
  int exploration_motions = 0;
  int total_motions = 0;
  double processing_time_s = 0;  // NNC sensing + train + test
  double insertion_time_s = 0;   // on the clock that ran
  // to_string(InsertionResult) (insertion_result.hpp): ok | force_limit | oscillation |
  // timeout | alter_abort | alter_near_misses | sensor_fault | motion_envelope | val_estop |
  // stopped. Text, not the enum: a report read back keeps whatever its writer said.
  std::string result = "stopped";
  double max_force_lb = 0;
  double mean_force_lb = 0;
  double depth_mm = 0;
  int kb_size = 0;                      // knowledge base size after the insertion
  std::optional<SettleFigures> settle;  // the waits after its moves (none: no move was read)
  std::string comment;
  std::vector<StepTrace> steps;
};

/// A report for insertion `index` of a plan that names it and has not run yet (result
/// "stopped").
[[nodiscard]] InsertionReport report_for(const InsertionPlan& plan, int index);

}  // namespace rac::cell
