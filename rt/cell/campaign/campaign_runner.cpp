#include "rt/cell/campaign/campaign_runner.hpp"

#include <cstdio>
#include <exception>
#include <iostream>

#include "io/jr3/mapping.hpp"
#include "nnc/kb_file.hpp"
#include "rt/cell/campaign/campaign_loop.hpp"
#include "rt/cell/campaign/cellsim_links.hpp"
#include "rt/cell/config/learning_profile_file.hpp"
#include "rt/cell/config/rac_config.hpp"
#include "rt/cell/controller/cell_controller.hpp"
#include "rt/cell/faults/inject_spec.hpp"
#include "rt/cell/insertion/insertion_procedure.hpp"
#include "rt/core/shared_memory.hpp"
#include "rt/core/sim_clock.hpp"

namespace rac::cell {
namespace {

void progress(const InsertionReport& r, std::size_t total) {
  std::fprintf(stderr, "insertion %d/%zu: %s, %d motions (%d alignment), %d new patterns\n",
               r.index, total, r.result.c_str(), r.total_motions, r.alignment_motions,
               r.new_patterns);
}

}  // namespace

CampaignReport run_campaign(const CampaignOptions& o) {
  if (o.clock != "sim" && o.clock != "real")
    throw CampaignError("--clock must be sim or real, not " + o.clock);
  CampaignPlan plan = load_campaign(o.campaign_file);
  if (o.insertions) {
    if (*o.insertions < 1) throw CampaignError("--insertions must be at least 1");
    if (static_cast<std::size_t>(*o.insertions) < plan.insertions.size())
      plan.insertions.resize(static_cast<std::size_t>(*o.insertions));
  }
  if (!o.profile.empty()) plan.profile = o.profile;
  std::vector<InjectSpec> specs;
  for (const auto& text : o.injections) specs.push_back(parse_inject_spec(text));

  const RacConfig config = load_rac_config(o.config_dir / "rac.toml");
  CellProfile profile = load_profile(profile_path(o.config_dir, plan.profile));
  const nnc::KnowledgeBase kb =
      nnc::load_knowledge_base(o.config_dir / plan.kb, profile.learning.kb_capacity);
  std::filesystem::create_directories(o.out_dir);
  const RunIdentity identity =
      identify_run(config, profile_path(o.config_dir, plan.profile), plan.seed);

  CellsimLinks sim(
      {o.config_dir, plan.insertions.front().parts, plan.seed, o.clock, o.out_dir / "cellsim.log"},
      config);
  CellController cell(config, profile, kb, sim.take_links(), o.out_dir);
  CampaignReport report;
  {
    // This thread joins the lock-step before anything runs on simulated time (cellsim holds
    // time at 0 until then), so start-up, calibration and the campaign all happen at the same
    // simulated instants on every run. It leaves before the loops stop: they sleep on the
    // clock and only wake when time moves.
    const auto participant = cell.join_lockstep();
    cell.start();
    for (const auto& s : specs) cell.inject(s);
    const auto calibrate = cell.supervisor("CALIBRATE");
    if (!calibrate.ok) throw CampaignError("cellsim refused CALIBRATE: " + calibrate.error);
    CampaignLoopHooks hooks;
    if (!o.quiet) {
      hooks.after_insertion = [](const InsertionReport& r, std::size_t total, bool) {
        progress(r, total);
      };
    }
    report = run_plan(cell, plan, hooks);
  }
  report.identity = identity;
  cell.stop();
  sim.stop();
  write_file_atomically(o.out_dir / "report.json", to_json(report));
  write_traces(o.out_dir / "traces", report);
  return report;
}

}  // namespace rac::cell
