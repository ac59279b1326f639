#pragma once
// `rac replay RECORDING.csv`: replays a recording (`rac run --record DIR`, console `record`)
// through `jr3sim --replay` and a Sampler with the recorded settings, and compares every cycle
// with the recorded one (rt/cell/recording/replay_check.hpp). Prints the comparison; exits 0
// when the replay is exact, 1 when it differs, 2 when the file is not a readable recording.
#include <CLI/CLI.hpp>
#include <string>

namespace rac::cell {

class ReplayCommand {
 public:
  void add_to(CLI::App& app);
  [[nodiscard]] bool parsed() const { return sub_ != nullptr && sub_->parsed(); }
  int run();

 private:
  CLI::App* sub_ = nullptr;
  std::string file_;
};

}  // namespace rac::cell
