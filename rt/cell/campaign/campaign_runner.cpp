#include "rt/cell/campaign/campaign_runner.hpp"

#include <cstdio>
#include <iostream>

#include "io/jr3/mapping.hpp"
#include "nnc/kb_file.hpp"
#include "rt/cell/campaign/cellsim_process.hpp"
#include "rt/cell/config/learning_profile_file.hpp"
#include "rt/cell/config/rac_config.hpp"
#include "rt/cell/controller/cell_controller.hpp"
#include "rt/cell/faults/inject_spec.hpp"
#include "rt/core/rt_capability.hpp"
#include "rt/core/shared_memory.hpp"
#include "rt/core/sim_clock.hpp"

namespace rac::cell {
namespace {

std::vector<std::string> cellsim_args(const CampaignOptions& o, const CampaignPlan& plan,
                                      const RacConfig& config) {
  std::vector<std::string> a{"--config-dir", o.config_dir.string(),
                             "--parts",      plan.insertions.front().parts,
                             "--seed",       std::to_string(plan.seed),
                             "--clock",      o.clock,
                             "--baud",       std::to_string(config.alter.baud),
                             "--period-ms",  std::to_string(config.alter.period_ms)};
  if (o.clock == "sim") {
    a.push_back("--clock-shm");
    a.push_back(rt::unique_shm_name("clock"));
  }
  a.push_back("--jr3-shm");
  a.push_back(rt::unique_shm_name("jr3"));
  return a;
}

// After a stop (force limit, abort...), the operator moves the peg away and resets.
bool reposition(CellController& cell) {
  (void)cell.supervisor("HOME");
  const auto r = cell.reset();
  return r.still_active.empty();
}

void progress(const InsertionReport& r, std::size_t total) {
  std::fprintf(stderr, "insertion %d/%zu: %s, %d motions (%d alignment), %d new patterns\n", r.index,
               total, r.result.c_str(), r.total_motions, r.alignment_motions, r.new_patterns);
}

}  // namespace

CampaignReport run_campaign(const CampaignOptions& o) {
  if (o.clock != "sim" && o.clock != "real") throw CampaignError("--clock must be sim or real, not " + o.clock);
  CampaignPlan plan = load_campaign(o.campaign_file);
  if (o.insertions) {
    if (*o.insertions < 1) throw CampaignError("--insertions must be at least 1");
    if (static_cast<std::size_t>(*o.insertions) < plan.insertions.size()) plan.insertions.resize(static_cast<std::size_t>(*o.insertions));
  }
  if (!o.profile.empty()) plan.profile = o.profile;
  std::vector<InjectSpec> specs;
  for (const auto& text : o.injections) specs.push_back(parse_inject_spec(text));

  const RacConfig config = load_rac_config(o.config_dir / "rac.toml");
  CellProfile profile = load_profile(profile_path(o.config_dir, plan.profile));
  const nnc::KnowledgeBase kb =
      nnc::load_knowledge_base(o.config_dir / plan.kb, profile.learning.kb_capacity);
  std::filesystem::create_directories(o.out_dir);

  CellsimProcess cellsim(own_bin_dir(), cellsim_args(o, plan, config), o.out_dir / "cellsim.log");
  std::optional<rt::SimClock> sim_clock;
  rt::Clock* clock = &rt::real_clock();
  if (o.clock == "sim") clock = &sim_clock.emplace(rt::SimClock::open(cellsim.link("clock")));
  jr3::MappedArea jr3 = jr3::open_sim_area(cellsim.link("jr3"));
  CellLinks links{clock, jr3.area,
                  val::SerialLine::open({cellsim.link("alter"), config.alter.baud}),
                  val::SerialLine::open({cellsim.link("supervisor"), config.supervisor.baud}), true};

  CellController cell(config, profile, kb, std::move(links), o.out_dir);
  cell.start();
  for (const auto& s : specs) cell.inject(s);
  const auto calibrate = cell.supervisor("CALIBRATE");
  if (!calibrate.ok) throw CampaignError("cellsim refused CALIBRATE: " + calibrate.error);

  CampaignReport report;
  report.campaign = plan.name;
  bool can_continue = true;
  for (std::size_t i = 0; i < plan.insertions.size(); ++i) {
    const int index = static_cast<int>(i + 1);
    InsertionReport r;
    if (can_continue) {
      r = cell.insert(plan.insertions[i], index);
    } else {
      r.index = index;
      r.parts = plan.insertions[i].parts;
      r.offset = plan.insertions[i].offset;
      r.learning = plan.insertions[i].learning;
      r.envelope = plan.insertions[i].envelope;
      r.result = "stopped";
      r.comment = "not run: the cell could not leave its safe state";
    }
    if (!o.quiet) progress(r, plan.insertions.size());
    report.insertions.push_back(std::move(r));
    if (can_continue && !cell.safety().motion_allowed()) can_continue = reposition(cell);
  }
  cell.fill_figures(report);
  const auto caps = rt::probe_capabilities();
  report.rt.preempt_rt = caps.preempt_rt;
  report.rt.isolated_cpus = caps.isolated_cpus;
  cell.stop();
  cellsim.stop();
  write_file_atomically(o.out_dir / "report.json", to_json(report));
  write_traces(o.out_dir / "traces", report);
  return report;
}

}  // namespace rac::cell
