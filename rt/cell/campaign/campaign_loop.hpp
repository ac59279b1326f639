#pragma once
// The one campaign loop, used by `rac campaign` and by the console's `campaign` job: runs a
// plan's insertions one after the other exactly as an operator would (run the insertion; after
// a stop the operator's usual move, peg home and reset; hold when the stop is the operator's
// own), and returns the per-insertion part of the report. The report is never lost: a
// controller that throws ends the campaign, and the insertion it was running and the ones it
// did not run are in the report with the reason.
#include <cstddef>
#include <functional>
#include <string>

#include "rt/cell/campaign/campaign_plan.hpp"
#include "rt/cell/campaign/campaign_report.hpp"
#include "rt/cell/safety/safety.hpp"

namespace rac::cell {

class CellController;

struct CampaignLoopHooks {
  /// Polled before each insertion: a non-empty reason holds the rest of the campaign (the
  /// console's stop of a campaign job).
  std::function<std::string()> cancelled;
  /// After each insertion, run or not (`ran` false: held, its comment says why).
  std::function<void(const InsertionReport&, std::size_t total, bool ran)> after_insertion;
};

/// Runs `plan` on a running controller. On the simulated clock the calling thread is a
/// lock-step participant for the whole campaign, so simulated time stands still between
/// insertions and the outcome never depends on how fast this thread is.
CampaignReport run_plan(CellController& cell, const CampaignPlan& plan,
                        const CampaignLoopHooks& hooks = {});

/// Why the campaign must hold before its next insertion, or "": an operator's stop or e-stop,
/// or VAL's e-stop, is the operator's to clear and is never reset by a campaign.
std::string operator_hold(const Safety& safety);

/// Any other safe state gets the operator's usual move (peg home, reset): "" when the cell
/// left it, else why it holds (a cause whose condition stays, e.g. a broken line).
std::string reposition(CellController& cell);

}  // namespace rac::cell
