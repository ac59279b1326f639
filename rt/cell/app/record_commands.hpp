#pragma once
// The console's `record` group: `record start [DIR]`, `record stop`, `record status`, over the
// controller's Recorder (rt/cell/recording/recorder.hpp). DIR is taken relative to the daemon's
// output directory (default: OUT/recordings); one that cannot be written is refused at
// `record start` with the system's reason. Each answers at once (no job): starting opens a
// file, stopping writes the trailer and renames it.
#include "io/console/command_registry.hpp"
#include "rt/cell/app/console_commands.hpp"
#include "rt/cell/controller/cell_controller.hpp"

namespace rac::cell {

void add_record_commands(console::CommandRegistry& registry, CellController& cell,
                         ConsoleSession& session);

/// "FILE: N samples, D dropped (seq A..B; the ring refused R while recording)" for a finished
/// recording (rac run prints it too).
std::string recording_summary_text(const RecordingSummary& s);

}  // namespace rac::cell
