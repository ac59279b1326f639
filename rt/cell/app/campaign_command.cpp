#include "rt/cell/app/campaign_command.hpp"

#include <iostream>

#include "nnc/errors.hpp"
#include "rt/cell/campaign/campaign_plots.hpp"
#include "rt/cell/campaign/campaign_runner.hpp"
#include "rt/cell/campaign/cellsim_process.hpp"
#include "rt/cell/config/rac_config.hpp"
#include "rt/cell/faults/inject_spec.hpp"

namespace rac::cell {

void CampaignCommand::add_to(CLI::App& app) {
  sub_ = app.add_subcommand("campaign", "run a campaign of insertions on the simulated cell");
  sub_->add_option("file", file_, "campaign file (config/campaigns/NAME.toml) or NAME")->required();
  sub_->add_option("--report", report_, "also write the JSON report here");
  sub_->add_option("--plots", plots_, "write gnuplot PNGs into this directory");
  sub_->add_option("--clock", clock_, "sim (lock-step, fast) or real (28 ms ALTER, 8 kHz)")
      ->check(CLI::IsMember({"sim", "real"}));
  sub_->add_option("--profile", profile_, "learning profile (config/profiles/NAME.toml)");
  sub_->add_option("--config-dir", config_dir_, "configuration directory (default ./config, then the installed etc/rac)");
  sub_->add_option("--out", out_dir_, "output directory (traces, report, EKB, logs)");
  sub_->add_option("--insertions", insertions_, "run only the first N insertions")->check(CLI::PositiveNumber);
  sub_->add_option("--inject", injections_, "fault to inject, KIND@WHERE[:ARG] (repeatable)");
  sub_->add_option("--units", units_, "table and plots: lb (lb, lb in) or si (N, N m)")
      ->check(CLI::IsMember({"lb", "si"}));
}

int CampaignCommand::run() {
  try {
    CampaignOptions o;
    o.config_dir = find_config_dir(config_dir_);
    o.campaign_file = file_;
    if (!std::filesystem::exists(o.campaign_file)) {
      o.campaign_file = o.config_dir / "campaigns" / (file_ + ".toml");
    }
    if (!std::filesystem::exists(o.campaign_file)) {
      std::cerr << "rac: campaign " << file_ << ": no such file (nor " << o.campaign_file.string() << ")\n";
      return 2;
    }
    o.clock = clock_;
    o.profile = profile_;
    if (insertions_ > 0) o.insertions = insertions_;
    o.injections = injections_;
    o.out_dir = out_dir_.empty() ? std::filesystem::path("rac-out") / o.campaign_file.stem() : std::filesystem::path(out_dir_);
    for (const auto& spec : injections_) (void)parse_inject_spec(spec);  // reject bad specs before starting
    const CampaignReport report = run_campaign(o);
    print_table(std::cout, report, parse_units(units_));
    std::cout << "ALTER: " << report.alter.cycles << " cycles, " << report.alter.late << " late, "
              << report.alter.repeated << " repeated, " << report.alter.aborts << " aborts, "
              << report.alter.near_misses << " near-misses; host budget "
              << report.alter.host_budget_us / 1000 << " ms; turnaround "
              << (report.clock == "sim" ? "n/a (the lock-step clock charges none)"
                                        : report.alter.turnaround.to_text())
              << " (clock " << report.clock << ")\n";
    std::cout << "report: " << (o.out_dir / "report.json").string() << "\n";
    if (!report_.empty()) {
      write_file_atomically(report_, to_json(report));
      std::cout << "report: " << report_ << "\n";
    }
    if (!plots_.empty()) {
      const auto pngs = write_plots(plots_, report, parse_units(units_));
      std::cout << "plots: " << plots_ << " (" << pngs.size() << " PNG files)\n";
    }
    return 0;
  } catch (const InjectSpecError& e) {
    std::cerr << "rac: " << e.what() << "\n";
    return 2;
  } catch (const ConfigError& e) {
    std::cerr << "rac: " << e.what() << "\n";
    return 2;
  } catch (const CampaignError& e) {
    std::cerr << "rac: " << e.what() << "\n";
    return 2;
  } catch (const nnc::NncError& e) {
    std::cerr << "rac: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "rac: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace rac::cell
