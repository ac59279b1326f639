#pragma once
// The console's one-word state queries and the present wrench, in the style of the UR
// dashboard server's `robotmode` / `safetystatus`: a script asks one word and gets one word,
// from a fixed, documented set, so it can compare strings instead of parsing a status line.
//
//   robotmode     IDLE     no console job runs; the cell waits for a command
//                 RUNNING  a job that moves the arm runs (insert, campaign)
//                 BUSY     a job that does not move the arm runs (bias, teach, kb, reset, ...)
//   safetystatus  NORMAL            no safety cause is active: motion is allowed
//                 OPERATOR_STOP     the operator's `stop` (or a restart after an unclean stop)
//                 PROTECTIVE_STOP   the cell stopped itself at a limit: force/moment limit,
//                                   motion envelope
//                 FAULT             a device or link failed: sensor fault, ALTER abort,
//                                   near-miss streak, link lost, knowledge base error
//                 VAL_EMERGENCY_STOP  VAL aborted ALTER for its own e-stop
//                 EMERGENCY_STOP    the operator's `estop` (cleared only by `acknowledge
//                                   estop` from the client holding control)
//   With several causes active, the most severe is named (the order above, last = most
//   severe); `status` and `faults` list every cause.
//
// Pure functions (no shared state); any non-RT thread. Allocate (std::string).
#include <cstdint>
#include <string>
#include <string_view>

#include "io/console/command_registry.hpp"
#include "io/console/job_runner.hpp"
#include "rt/cell/campaign/display_units.hpp"
#include "rt/cell/sampler/wrench_sample.hpp"

namespace rac::cell {

/// The robotmode word for the console job running now (its topic; "" when none).
[[nodiscard]] std::string_view robot_mode(std::string_view running_job) noexcept;

/// The safetystatus word for a Safety::active_mask().
[[nodiscard]] std::string_view safety_status(std::uint32_t active_mask) noexcept;

/// The `wrench` reply: "fx=.. fy=.. fz=.. mx=.. my=.. mz=.. force_unit=lb moment_unit=lb_in
/// flags=0x0 seq=N t=S flag_words=none" in `units` (three decimals; the sample as the sampler
/// published it: tared, gravity-compensated, filtered, in the tool frame; t in seconds of the
/// cell's clock; flag_words last because describe_sample_flags() may hold blanks).
[[nodiscard]] std::string format_wrench(const WrenchSample& sample, DisplayUnits units);

class CellController;
/// Registers robotmode, safetystatus and `wrench [lb|si]` (default `units`, the daemon's
/// --units). Read-only commands: any client may send them.
void register_query_commands(console::CommandRegistry& registry, CellController& cell,
                             console::JobRunner& jobs, DisplayUnits units);

}  // namespace rac::cell
