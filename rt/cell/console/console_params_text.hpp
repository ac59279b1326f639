#pragma once
// (rt/cell/console/: the console layer's text, below rt/cell/app/ and rt/cell/desk/, which
// both show it.)
// The console's `get`/`set` of the run-time parameters (max_steps, end_depth_mm): their names,
// ranges and text. A change applies from the next insertion (CellController::
// update_insertion_params). Any thread.
#include <string>

#include "rt/cell/controller/cell_controller.hpp"

namespace rac::cell {

/// The parameter's value as text, or "unknown".
[[nodiscard]] std::string get_param(const CellController& cell, const std::string& name);
/// "" or the reason it refused (out of range, not a whole number, an unknown name).
[[nodiscard]] std::string set_param(CellController& cell, const std::string& name, double value);

}  // namespace rac::cell
