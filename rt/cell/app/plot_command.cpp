#include "rt/cell/app/plot_command.hpp"

#include <filesystem>
#include <iostream>

#include "cli/cli.hpp"
#include "rt/cell/campaign/campaign_plots.hpp"
#include "rt/cell/campaign/campaign_report.hpp"
#include "rt/cell/campaign/trace_csv.hpp"

namespace rac::cell {
namespace {

// The insertions' steps from their trace files, where they exist. @return how many were read.
int attach_traces(CampaignReport& report, const std::filesystem::path& dir) {
  int read = 0;
  for (auto& ins : report.insertions) {
    const auto file = trace_file(dir, ins.index);
    if (!std::filesystem::exists(file)) continue;
    ins.steps = load_trace(file);
    ++read;
  }
  return read;
}

}  // namespace

void PlotCommand::add_to(CLI::App& app) {
  sub_ = app.add_subcommand("plot", "draw the plots of a saved report.json again");
  sub_->add_option("report", report_, "report (JSON written by rac campaign)")->required();
  sub_->add_option("--traces", traces_, "trace CSVs (default: REPORT's folder/traces)");
  sub_->add_option("--out", out_, "where the PNGs go (default: REPORT's folder/plots)");
  sub_->add_option("--units", units_, "units of the plots: lb (lb, lb in) or si (N, N m)")
      ->check(CLI::IsMember({"lb", "si"}));
}

int PlotCommand::run() {
  const std::filesystem::path report_file = report_;
  const auto folder = report_file.has_parent_path() ? report_file.parent_path() : ".";
  const std::filesystem::path traces =
      traces_.empty() ? folder / "traces" : std::filesystem::path(traces_);
  const std::filesystem::path out = out_.empty() ? folder / "plots" : std::filesystem::path(out_);
  CampaignReport report;
  int with_steps = 0;
  try {
    report = load_report(report_file);
    with_steps = attach_traces(report, traces);
  } catch (const ReportError& e) {
    std::cerr << "rac plot: " << e.what() << "\n";
    return cli::kUsage;
  } catch (const TraceError& e) {
    std::cerr << "rac plot: " << e.what() << "\n";
    return cli::kUsage;
  }
  try {
    const auto pngs = write_plots(out, report, parse_units(units_));
    std::cout << "plots: " << out.string() << " (" << pngs.size() << " PNG files; " << with_steps
              << " of " << report.insertions.size() << " insertions with a trace in "
              << traces.string() << ")\n";
    return cli::kOk;
  } catch (const std::exception& e) {
    std::cerr << "rac plot: into " << out.string() << ": " << e.what() << "\n";
    return cli::kFailure;
  }
}

}  // namespace rac::cell
