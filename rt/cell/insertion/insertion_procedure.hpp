#pragma once
// One insertion, as the cell's procedure runs it (BRIEF, "Every insertion"):
// the loop over InsertionStep (insertion_step.hpp, where the procedure's rules
// are), from wherever the scenario placed the peg until a step decides to stop:
//
//   start → step(reading) → step(next reading) → ... → a stop → finish: the
//   report
//
// The stops: the tip end_depth_mm below the top face ("ok"), safety (force
// limit, sensor fault, ALTER abort, operator stop, ...), an error-recovery
// decision (F >= F_limit), an oscillation, the step limit (timeout), no motion
// for a contact pattern, a move that failed, no steady reading after a move.
//
// The procedure runs on whatever thread calls it (today the caller of
// CellController::insert; not hard real-time); it waits only through the ports
// (settle on the cell's clock, ALTER confirmations). It allocates (traces),
// which is fine off the real-time threads.
#include "rt/cell/insertion/insertion_plan.hpp"
#include "rt/cell/insertion/insertion_report.hpp"
#include "rt/cell/insertion/insertion_step.hpp"

namespace rac::cell {

/// Runs insertion `index` (1-based) of `plan`: start, steps until one stops,
/// the report.
InsertionReport run_insertion(InsertionContext& ctx, const InsertionPlan& plan, int index);

}  // namespace rac::cell
