#pragma once
// A report's share from the controller (CellController::figures(), rt/cell/report/
// loop_figures.hpp) copied into the campaign's report.
#include "rt/cell/campaign/campaign_report.hpp"

namespace rac::cell {

/// Fills the report's clock, profile, loop, link and RT figures and its fault records.
inline void fill_figures(CampaignReport& report, const CellFigures& cell) {
  report.clock = cell.clock;
  report.profile = cell.profile;
  report.alter = cell.alter;
  if (cell.sampler_ran) report.sampler = cell.sampler;
  report.predict = cell.predict;
  report.retrain = cell.retrain;
  report.rt.sched_fifo = cell.sched_fifo;
  report.rt.mlockall = cell.mlockall;
  report.faults = cell.faults;
}

}  // namespace rac::cell
