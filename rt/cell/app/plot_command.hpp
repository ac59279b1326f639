#pragma once
// `rac plot REPORT.json [--traces DIR] [--out DIR] [--units lb|si]`: the plots of a saved report,
// drawn again (the campaign plot and, for every insertion whose trace CSV is found, its step plot).
// Traces default to REPORT's folder/traces (where `rac campaign` writes them), plots to
// REPORT's folder/plots.
#include <CLI/CLI.hpp>
#include <string>

namespace rac::cell {

class PlotCommand {
 public:
  void add_to(CLI::App& app);
  [[nodiscard]] bool parsed() const { return sub_ != nullptr && sub_->parsed(); }
  /// @return 0 when plotted; 2 when the report or a trace does not read (the message names the
  /// file and the problem); 1 when gnuplot failed.
  int run();

 private:
  CLI::App* sub_ = nullptr;
  std::string report_;
  std::string traces_;
  std::string out_;
  std::string units_ = "lb";
};

}  // namespace rac::cell
