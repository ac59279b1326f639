#pragma once
// `rac campaign FILE`: starts the simulated cell, runs a campaign's insertions one after the
// other through the one campaign loop (campaign_loop.hpp), exactly as an operator would through
// the console, and reports.
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "rt/cell/campaign/campaign_plan.hpp"
#include "rt/cell/campaign/campaign_report.hpp"

namespace rac::cell {

struct CampaignOptions {
  std::filesystem::path campaign_file;
  std::filesystem::path config_dir;     // holds rac.toml, cell/, kb/, profiles/
  std::string clock = "sim";            // sim | real
  std::string profile;                  // overrides the campaign's profile when set
  std::optional<int> insertions;        // run only the first N
  std::vector<std::string> injections;  // fault specs (inject_spec.hpp)
  std::filesystem::path out_dir = "rac-out";
  bool quiet = false;  // no per-insertion progress lines
};

/// Runs the campaign and returns its report (also written as out_dir/report.json, traces,
/// the saved EKB and the cellsim log). @throw CampaignError / ConfigError / CellsimError on
/// bad input or a cell that cannot start; a failed insertion is a result, not an exception.
CampaignReport run_campaign(const CampaignOptions& options);

}  // namespace rac::cell
