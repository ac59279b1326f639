#include "rt/cell/campaign/cellsim_links.hpp"

#include "rt/cell/campaign/simulated_scenario.hpp"
#include "rt/core/shared_memory.hpp"

namespace rac::cell {

std::vector<std::string> simulator_placement(const ThreadsConfig& t) {
  // Just below the loop each simulated device feeds, on that loop's CPU: a stall of the CPU
  // then stops the device and its reader together, as it never could on real hardware.
  const auto below = [](int priority) {
    return std::to_string(priority > 1 ? priority - 1 : priority);
  };
  return {"--dsp-cpu", std::to_string(t.sampler_cpu), "--dsp-priority", below(t.sampler_priority),
          "--val-cpu", std::to_string(t.alter_cpu),   "--val-priority", below(t.alter_priority)};
}

CellsimLinks::CellsimLinks(const CellsimOptions& o, const RacConfig& config) : config_(config) {
  std::vector<std::string> args{"--config-dir", o.config_dir.string(),
                                "--parts",      o.parts,
                                "--seed",       std::to_string(o.seed),
                                "--clock",      o.clock,
                                "--baud",       std::to_string(config.alter.baud),
                                "--period-ms",  std::to_string(config.alter.period_ms),
                                "--wire",       config.alter.simulator_wire,
                                "--jr3-shm",    rt::unique_shm_name("jr3")};
  if (o.clock == "sim") {
    args.push_back("--clock-shm");
    args.push_back(rt::unique_shm_name("clock"));
    // Simulated time starts when our first thread joins the lock-step, not when cellsim is
    // ready: the time our own start-up takes must not shift the campaign (run_campaign).
    args.push_back("--hold-until-joined");
  }
  if (o.clock == "real") {
    for (const auto& a : simulator_placement(config.threads)) args.push_back(a);
  }
  process_ = std::make_unique<CellsimProcess>(own_bin_dir(), args, o.log_file);
  if (o.clock == "sim") sim_clock_.emplace(rt::SimClock::open(process_->link("clock")));
  jr3_ = jr3::open_sim_area(process_->link("jr3"));
}

CellLinks CellsimLinks::take_links() {
  rt::Clock* clock = sim_clock_ ? static_cast<rt::Clock*>(&*sim_clock_) : &rt::real_clock();
  return CellLinks{clock,
                   jr3_.area,
                   val::SerialLine::open({process_->link("alter"), config_.alter.baud}),
                   val::SerialLine::open({process_->link("supervisor"), config_.supervisor.baud}),
                   simulated_scenario,
                   process_->pid()};
}

}  // namespace rac::cell
