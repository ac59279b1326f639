#pragma once
// `rac campaign FILE.toml --report out.json [--plots DIR] [--clock sim|real] [--insertions N]
//  [--inject SPEC]... [--profile NAME] [--config-dir DIR] [--out DIR]`
#include <CLI/CLI.hpp>
#include <string>
#include <vector>

namespace rac::cell {

class CampaignCommand {
 public:
  void add_to(CLI::App& app);
  [[nodiscard]] bool parsed() const { return sub_ != nullptr && sub_->parsed(); }
  /// Runs it; returns the exit code (0 when the campaign ran, whatever its results; 2 on bad
  /// input; 1 when the cell could not run).
  int run();

 private:
  CLI::App* sub_ = nullptr;
  std::string file_;
  std::string report_;
  std::string plots_;
  std::string clock_ = "sim";
  std::string profile_;
  std::string config_dir_;
  std::string out_dir_;
  int insertions_ = 0;
  std::vector<std::string> injections_;
  std::string units_ = "lb";
};

}  // namespace rac::cell
