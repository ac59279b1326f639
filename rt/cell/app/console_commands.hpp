#pragma once
// The operator's commands on the console (io/console's registry): each one a thin handler
// over the CellController. Commands that move the arm or touch the NNC (insert, campaign,
// bias, teach, kb load/save, reset) run as console jobs on the control thread, one at a time;
// status, result, latency, faults, get, set, learn, place, parts, stop, estop and inject
// answer at once. Commands that move the arm (insert, campaign) are refused while the cell is
// in its safe state: the operator's `reset` comes first.
#include <array>
#include <filesystem>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>

#include "io/console/command_registry.hpp"
#include "io/console/job_runner.hpp"
#include "rt/cell/app/console_kb.hpp"
#include "rt/cell/campaign/display_units.hpp"
#include "rt/cell/controller/cell_controller.hpp"

namespace rac::cell {

/// Run-time state the console keeps between commands (the next insertion's settings). Must
/// outlive the JobRunner: jobs read it.
struct ConsoleSession {
  std::mutex mutex;
  std::string parts = "circular-chamfered";
  std::array<double, 3> offset{};  // last `place`
  int insertions = 0;              // insertions run so far
  int campaigns = 0;               // campaigns started so far (names their report folders)
  std::string last_job = "none";   // the last finished job's outcome, for `result`
  std::filesystem::path config_dir;
  std::filesystem::path out_dir;  // campaign reports go to out_dir/campaign-NNN-NAME/
  std::filesystem::path kb_dir;   // `kb load|save FILE` stay inside it (the telemetry dir)
  DisplayUnits units = DisplayUnits::kImperial;  // `rac run --units`: set before the server starts

  std::set<console::ClientId> refuse_when_busy;  // `jobs queue off`: ERR busy, not a queue
  std::optional<console::ClientId> controller;   // console_control.hpp: who holds control
  std::filesystem::path
      kb_file;     // the knowledge base file loaded last (start-up, kb load, campaign)
  KbView kb_view;  // `kb show`, taken on the job thread (console_kb.hpp)
  std::string kb_view_taken = "never";

  /// The JobRunner's publish hook calls this with every event; it keeps a job's end ("done ...",
  /// "failed ...", "cancelled ...") for `result`. @return true for a job that ran to its end
  /// (done or failed: published on the job's thread, with no job running).
  bool record_job(std::string_view topic, std::string_view outcome);
  /// Whether `client`'s jobs queue behind a running one (the default) or are refused.
  [[nodiscard]] console::JobWait wait_for(console::ClientId client);
};

/// Takes `kb show`'s view of the cell's knowledge base. The job thread with no job running
/// (the publish hook, when record_job() returned true) or before the console starts.
void refresh_kb_view(CellController& cell, ConsoleSession& session, std::string taken);

/// Registers every operator command on `registry`.
void register_console_commands(console::CommandRegistry& registry, CellController& cell,
                               console::JobRunner& jobs, ConsoleSession& session);

}  // namespace rac::cell
