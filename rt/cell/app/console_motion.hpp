#pragma once
// The console's commands that move the arm: place and parts (where and with what the next
// insertion starts, simulation), insert, campaign (the one campaign loop, its report written
// like `rac campaign` writes it) and bias. insert and campaign are refused in the safe state;
// each insertion a job runs is published as "EVENT insertion ..." (key=value words).
#include "io/console/command_registry.hpp"
#include "io/console/job_runner.hpp"
#include "rt/cell/app/console_commands.hpp"
#include "rt/cell/controller/cell_controller.hpp"

namespace rac::cell {

/// Registers place, parts, insert, campaign and bias on `registry`.
void add_motion_commands(console::CommandRegistry& registry, CellController& cell,
                         console::JobRunner& jobs, ConsoleSession& session);

}  // namespace rac::cell
