#include "rt/cell/campaign/campaign_loop.hpp"

#include <exception>
#include <utility>

#include "rt/cell/campaign/cell_figures.hpp"
#include "rt/cell/controller/cell_controller.hpp"
#include "rt/cell/insertion/insertion_procedure.hpp"
#include "rt/core/rt_capability.hpp"

namespace rac::cell {

std::string operator_hold(const Safety& safety) {
  if (safety.active(SafetyCause::kOperatorStop) || safety.active(SafetyCause::kEmergencyStop)) {
    return "operator stop (" + safety.describe_active() + "): the cell holds until 'reset'";
  }
  if (safety.active(SafetyCause::kValEStop)) {
    return "e-stop on VAL (" + safety.describe_active() + "): the cell holds until 'reset'";
  }
  return "";
}

std::string reposition(CellController& cell) {
  Safety& safety = cell.safety();
  if (safety.motion_allowed()) return "";
  (void)cell.scenario().home();  // the hardware has no home to go to: it refuses
  const auto r = cell.reset();
  if (r.still_active.empty()) return "";
  return "the cell could not leave its safe state (" + safety.describe_active() + ")";
}

namespace {

InsertionReport not_run(const InsertionPlan& plan, int index, const std::string& why) {
  InsertionReport r = report_for(plan, index);
  r.result = "stopped";
  r.comment = "not run: " + why;
  return r;
}

// One insertion, or the reason it is not run. An exception from the controller (the supervisor
// line or cellsim gone) becomes the reason that holds the rest of the campaign.
InsertionReport run_one(CellController& cell, const CampaignLoopHooks& hooks,
                        const InsertionPlan& plan, int index, std::string& held, bool& ran) {
  ran = false;
  try {
    if (held.empty()) held = operator_hold(cell.safety());
    if (held.empty() && hooks.cancelled) held = hooks.cancelled();
    if (held.empty()) held = reposition(cell);
    if (held.empty()) {
      ran = true;
      return cell.insert(plan, index);
    }
  } catch (const std::exception& e) {
    held = std::string("controller error: ") + e.what();
    if (ran) {
      InsertionReport r = report_for(plan, index);
      r.result = "stopped";
      r.comment = held;
      return r;
    }
  }
  return not_run(plan, index, held);
}

}  // namespace

CampaignReport run_plan(CellController& cell, const CampaignPlan& plan,
                        const CampaignLoopHooks& hooks) {
  const auto participant = cell.join_lockstep();
  CampaignReport report;
  report.campaign = plan.name;
  const std::size_t total = plan.insertions.size();
  std::string held;  // once set, the rest of the campaign is not run, for this reason
  for (std::size_t i = 0; i < total; ++i) {
    bool ran = false;
    InsertionReport r =
        run_one(cell, hooks, plan.insertions[i], static_cast<int>(i + 1), held, ran);
    if (hooks.after_insertion) hooks.after_insertion(r, total, ran);
    report.insertions.push_back(std::move(r));
  }
  // The last insertion's stop gets the operator's usual move too: the cell is left ready.
  if (held.empty() && operator_hold(cell.safety()).empty()) {
    try {
      (void)reposition(cell);
    } catch (const std::exception&) {
      // The report is complete; a cell that cannot be homed now is the next command's error.
    }
  }
  fill_figures(report, cell.figures());
  const auto caps = rt::probe_capabilities();
  report.rt.preempt_rt = caps.preempt_rt;
  report.rt.isolated_cpus = caps.isolated_cpus;
  return report;
}

}  // namespace rac::cell
