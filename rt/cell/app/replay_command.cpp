#include "rt/cell/app/replay_command.hpp"

#include <iostream>

#include "cli/cli.hpp"
#include "io/jr3/csv_replay.hpp"
#include "rt/cell/campaign/cellsim_process.hpp"
#include "rt/cell/recording/recording_file.hpp"
#include "rt/cell/recording/replay_check.hpp"

namespace rac::cell {

void ReplayCommand::add_to(CLI::App& app) {
  sub_ = app.add_subcommand(
      "replay", "replay a recording through jr3sim and the sampler, and compare (exit 0: exact)");
  sub_->add_option("recording", file_, "a recording (rac run --record DIR, console record)")
      ->required();
}

int ReplayCommand::run() {
  try {
    const ReplayComparison c = replay_recording(file_, own_bin_dir() / "jr3sim");
    std::cout << file_ << ": " << describe(c) << std::endl;
    return c.exact() ? cli::kOk : cli::kFailure;
  } catch (const jr3::CsvError& e) {
    std::cerr << "rac replay: " << e.what() << "\n";
    return cli::kUsage;
  } catch (const RecordingError& e) {
    std::cerr << "rac replay: " << e.what() << "\n";
    return cli::kUsage;
  } catch (const std::exception& e) {
    std::cerr << "rac replay: " << e.what() << "\n";
    return cli::kFailure;
  }
}

}  // namespace rac::cell
