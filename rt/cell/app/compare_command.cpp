#include "rt/cell/app/compare_command.hpp"

#include <iostream>

#include "rt/cell/campaign/campaign_plots.hpp"
#include "rt/cell/campaign/campaign_report.hpp"
#include "rt/cell/campaign/display_units.hpp"

namespace rac::cell {

void CompareCommand::add_to(CLI::App& app) {
  sub_ = app.add_subcommand("compare",
                            "compare two reports of one campaign (e.g. profile original vs rac)");
  sub_->add_option("a", a_, "report A (JSON written by rac campaign --report)")->required();
  sub_->add_option("b", b_, "report B, of the same campaign")->required();
  sub_->add_option("--plots", plots_, "write comparison.png (both profiles) into this directory");
  sub_->add_option("--units", units_, "forces in the tables: lb or si (N)")
      ->check(CLI::IsMember({"lb", "si"}))
      ->capture_default_str();
}

int CompareCommand::run() {
  CampaignReport a, b;
  ReportComparison comparison;
  try {
    a = load_report(a_);
    b = load_report(b_);
    comparison = compare_reports(a, a_, b, b_);
  } catch (const ReportError& e) {
    std::cerr << "rac compare: " << e.what() << "\n";
    return 2;
  }
  print_comparison(std::cout, a, a_, b, b_, comparison, parse_units(units_));
  if (plots_.empty()) return 0;
  try {
    std::cout << "plot: " << write_comparison_plot(plots_, {a, b}).string() << "\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "rac compare: plot into " << plots_ << ": " << e.what() << "\n";
    return 1;
  }
}

}  // namespace rac::cell
