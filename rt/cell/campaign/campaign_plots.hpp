#pragma once
// Plots of a campaign with gnuplot (PNG), like the original's figures: per insertion |F| with
// the force limit, the forces, the moments, the depth and the motion of every step (learn,
// recall, explore and error-recovery steps marked; a failure's cause in red in the title and
// its last step marked in every panel); per campaign the alignment motions per insertion with
// failures and their cause marked, and the knowledge base's growth. Force and moment axes span
// at least ±1 lb / ±1 lb·in so that sensor noise does not look like contact. The .gp scripts
// name their files relative to their folder (gnuplot runs there).
#include <filesystem>
#include <string>
#include <vector>

#include "rt/cell/campaign/campaign_report.hpp"
#include "rt/cell/campaign/display_units.hpp"

namespace rac::cell {

/// Writes the data files and gnuplot scripts into `dir` and runs gnuplot on them.
/// @return the PNG files written. @throw std::runtime_error when gnuplot is missing or fails.
std::vector<std::filesystem::path> write_plots(const std::filesystem::path& dir,
                                               const CampaignReport& report,
                                               DisplayUnits units = DisplayUnits::kImperial);

/// Side-by-side plot of several reports of the same campaign (e.g. profile original vs rac),
/// dir/comparison.png: alignment motions per insertion, one curve per report (failures
/// crossed), the learning states shaded (from the first report: the campaign is the same), and
/// below it the knowledge base's growth of each. @throw std::runtime_error as write_plots;
/// std::invalid_argument when `reports` is empty.
std::filesystem::path write_comparison_plot(const std::filesystem::path& dir,
                                            const std::vector<CampaignReport>& reports);

}  // namespace rac::cell
