#pragma once
// The operator's commands on the console (io/console's registry): each one a thin handler
// over the CellController. Commands that move the arm or touch the NNC (insert, campaign,
// bias, teach, place, kb load/save, reset) run as console jobs on the control thread, one at
// a time; status, latency, faults, get, learn, stop, estop and inject answer at once.
#include <filesystem>
#include <memory>
#include <mutex>
#include <string>

#include "io/console/command_registry.hpp"
#include "io/console/job_runner.hpp"
#include "rt/cell/controller/cell_controller.hpp"

namespace rac::cell {

/// Run-time state the console keeps between commands (the next insertion's settings).
struct ConsoleSession {
  std::mutex mutex;
  std::string parts = "circular-chamfered";
  std::array<double, 3> offset{};   // last `place`
  std::string learning = "ON";      // `learn on|off|start|stop`: applies to the next insertion
  int insertions = 0;               // insertions run so far
  std::filesystem::path config_dir;
};

/// Registers every operator command on `registry`.
void register_console_commands(console::CommandRegistry& registry, CellController& cell,
                               console::JobRunner& jobs, ConsoleSession& session);

}  // namespace rac::cell
