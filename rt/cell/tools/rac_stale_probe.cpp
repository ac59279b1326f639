// rac-stale-probe: how often the sampler's stale rule trips on the real clock against the
// simulated cell, with the simulator's threads placed as rac places them (fixed) or as they
// were before issue 12 (--shipped: the DSP unpinned at SCHED_FIFO 60, VAL unpinned at 70).
// No insertion runs: cellsim idles with VAL's supervisor line open, its DSP writing 8 kHz,
// and a sampler like the controller's (rac.toml's [threads], 8 kHz, 40 stale cycles) counts
// each time kStale comes on (nothing latches here, so every stall is counted once).
//
//   rac-stale-probe [--seconds S] [--shipped] [--config-dir D]
// Prints one JSON line: {"placement":"fixed|shipped","seconds":..,"stale_trips":..,
// "trips_per_min":..,"count1_stops":..,"count_x_stops":..,"samples":..,"overruns":..,
// "load_avg":"..."}.
#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "io/jr3/mapping.hpp"
#include "rt/cell/campaign/cellsim_links.hpp"
#include "rt/cell/campaign/cellsim_process.hpp"
#include "rt/cell/config/rac_config.hpp"
#include "rt/cell/sampler/sampler.hpp"
#include "rt/core/periodic_loop.hpp"
#include "rt/core/realtime_thread.hpp"
#include "rt/core/shared_memory.hpp"

namespace {

std::string load_avg() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

// cellsim on the real clock with its own shared memory, its threads placed as rac places them
// (fixed) or as shipped before issue 12.
std::vector<std::string> cellsim_args(const std::filesystem::path& dir, const std::string& shm,
                                      bool shipped, const rac::cell::ThreadsConfig& threads) {
  std::vector<std::string> args{"--config-dir", dir.string(), "--clock", "real", "--jr3-shm", shm};
  const std::vector<std::string> placement =
      shipped ? std::vector<std::string>{"--dsp-cpu", "-1", "--dsp-priority", "60",
                                         "--val-cpu", "-1", "--val-priority", "70"}
              : rac::cell::simulator_placement(threads);
  args.insert(args.end(), placement.begin(), placement.end());
  return args;
}

struct StaleCounts {
  std::uint64_t trips = 0, count1 = 0, count_x = 0, samples = 0, overruns = 0;
  bool sched_fifo = false;  // the sampler thread got its real-time priority
};

// Runs `sampler` at 8 kHz on rac's sampler thread for `seconds` (after 0.5 s of warm-up) and
// counts each time kStale comes on, and which counter stopped.
StaleCounts count_stale_trips(rac::cell::Sampler& sampler, const rac::cell::ThreadsConfig& threads,
                              double seconds) {
  using namespace rac;
  StaleCounts n;
  std::atomic<bool> stop{false};
  rt::RtThread thread;
  const rt::Nanos period = rt::kNanosPerSecond / 8000;
  const rt::Nanos end = rt::real_clock().now() + rt::from_seconds(seconds + 0.5);
  thread.start({"rac-sampler", threads.sampler_cpu, threads.sampler_priority, 64 * 1024}, [&] {
    rt::PeriodicLoop loop(rt::real_clock(), period);
    bool was_stale = false;
    std::uint64_t warmup = 4000;  // 0.5 s: the DSP's filters fill, count1 starts moving
    loop.run(stop, [&] {
      const auto& s = sampler.step(loop.cycle_start());
      if (warmup > 0) {
        --warmup;
      } else {
        ++n.samples;
        const bool stale = s.has(cell::sample_flag::kStale);
        if (stale && !was_stale) {
          ++n.trips;
          n.count1 += s.has(cell::sample_flag::kCount1Stopped) ? 1 : 0;
          n.count_x += s.has(cell::sample_flag::kCountXStopped) ? 1 : 0;
        }
        was_stale = stale;
      }
      if (loop.cycle_start() >= end) stop = true;
    });
    n.overruns = loop.overruns();
  });
  thread.join();
  n.sched_fifo = thread.report().realtime();
  return n;
}

void print_counts(const StaleCounts& n, bool shipped) {
  const double minutes = static_cast<double>(n.samples) / 8000.0 / 60.0;
  std::printf(
      "{\"placement\":\"%s\",\"seconds\":%.1f,\"stale_trips\":%llu,\"trips_per_min\":%.2f,"
      "\"count1_stops\":%llu,\"count_x_stops\":%llu,\"samples\":%llu,\"overruns\":%llu,"
      "\"sched_fifo\":%s,\"load_avg\":\"%s\"}\n",
      shipped ? "shipped" : "fixed", static_cast<double>(n.samples) / 8000.0,
      static_cast<unsigned long long>(n.trips),
      minutes > 0 ? static_cast<double>(n.trips) / minutes : 0.0,
      static_cast<unsigned long long>(n.count1), static_cast<unsigned long long>(n.count_x),
      static_cast<unsigned long long>(n.samples), static_cast<unsigned long long>(n.overruns),
      n.sched_fifo ? "true" : "false", load_avg().c_str());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rac-stale-probe: stale-sensor trips per minute on the real clock"};
  double seconds = 60;
  bool shipped = false;
  std::string config_dir;
  app.add_option("--seconds", seconds, "how long to sample")->check(CLI::Range(1.0, 3600.0));
  app.add_flag("--shipped", shipped, "the simulator's threads as before issue 12 (unpinned)");
  app.add_option("--config-dir", config_dir, "configuration directory");
  CLI11_PARSE(app, argc, argv);
  using namespace rac;
  try {
    const auto dir = cell::find_config_dir(config_dir);
    const cell::RacConfig config = cell::load_rac_config(dir / "rac.toml");
    const std::string shm = rt::unique_shm_name("jr3-probe");
    cell::CellsimProcess sim(cell::own_bin_dir(), cellsim_args(dir, shm, shipped, config.threads));
    jr3::MappedArea area = jr3::open_sim_area(sim.link("jr3"));
    cell::SamplerConfig sc;
    sc.filter = config.sensor.filter;
    sc.stale_cycles = config.sensor.stale_cycles;
    cell::Sampler sampler(area.area, sc);
    (void)rt::lock_memory();
    const StaleCounts counts = count_stale_trips(sampler, config.threads, seconds);
    sim.stop();
    print_counts(counts, shipped);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "rac-stale-probe: " << e.what() << "\n";
    return 1;
  }
}
