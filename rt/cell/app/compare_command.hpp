#pragma once
// `rac compare A.json B.json [--plots DIR]`: two reports of one campaign side by side
// (typically `--profile original` vs `--profile rac`): per insertion, per group (offset and
// learning state; per envelope for random campaigns) and the B/A ratios of the mean motions
// and forces; with --plots, DIR/comparison.png.
#include <CLI/CLI.hpp>
#include <string>

namespace rac::cell {

class CompareCommand {
 public:
  void add_to(CLI::App& app);
  [[nodiscard]] bool parsed() const { return sub_ != nullptr && sub_->parsed(); }
  /// @return 0 when compared; 2 when a file is missing, unreadable, not a report, or the two
  /// are not of the same campaign (the message names the file and the problem); 1 when the
  /// plot could not be drawn.
  int run();

 private:
  CLI::App* sub_ = nullptr;
  std::string a_;
  std::string b_;
  std::string plots_;
  std::string units_ = "lb";  // --units: forces in the tables
};

}  // namespace rac::cell
