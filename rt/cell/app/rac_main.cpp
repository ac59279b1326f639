// rac: the Robotic Assembly Controller's command-line entry point.
//
//   rac doctor                                   the machine's real-time capabilities
//   rac campaign FILE.toml --report out.json     a campaign on the simulated cell
//   rac run                                      the daemon with its operator console
//   rac compare A.json B.json [--plots DIR]      two reports of one campaign side by side
//   rac plot REPORT.json [--out DIR]             the plots of a saved report
//   rac replay RECORDING.csv                     a recording replayed and compared
// Exit codes: 0 ok, 1 failure, 2 usage (cli/cli.hpp). Logs go to stderr, tables and data to
// stdout.
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>

#include <iostream>

#include "cli/cli.hpp"
#include "rt/cell/app/campaign_command.hpp"
#include "rt/cell/app/compare_command.hpp"
#include "rt/cell/app/plot_command.hpp"
#include "rt/cell/app/replay_command.hpp"
#include "rt/cell/app/run_command.hpp"
#include "rt/cell/doctor.hpp"

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("rac"));
  CLI::App app{"rac - the Robotic Assembly Controller"};
  rac::cli::prepare(app, "rac");
  app.require_subcommand(1);
  auto* doctor = app.add_subcommand("doctor", "report the machine's real-time capabilities");
  rac::cell::CampaignCommand campaign;
  campaign.add_to(app);
  rac::cell::RunCommand run;
  run.add_to(app);
  rac::cell::CompareCommand compare;
  compare.add_to(app);
  rac::cell::PlotCommand plot;
  plot.add_to(app);
  rac::cell::ReplayCommand replay;
  replay.add_to(app);
  RAC_CLI_PARSE(app, argc, argv);
  if (doctor->parsed()) return rac::cell::run_doctor(std::cout);
  if (campaign.parsed()) return campaign.run();
  if (run.parsed()) return run.run();
  if (compare.parsed()) return compare.run();
  if (plot.parsed()) return plot.run();
  if (replay.parsed()) return replay.run();
  return rac::cli::kOk;
}
