// jr3sim: the simulated JR3 receiver DSP as a process of its own.
//
// Live mode (--shm NAME): creates the POSIX shm data area NAME, runs DspEmulator at 8 kHz on
// a rac::rt::Clock (the real clock, or the lock-step SimClock NAME given by --sim-clock, as a
// registered participant) and feeds it from a constant level (--constant), a CSV replay
// (--replay, looped; the format, old files and rac's recordings, is in io/jr3/csv_replay.hpp)
// and a script (--script, dsp_script.hpp), added together. --rate 0 runs as
// fast as possible (real clock only), which tests use to stress torn reads. It stops at
// --samples, at a script's `end`, on SIGINT/SIGTERM, or when the simulated clock shuts down,
// and unlinks NAME on the way out.
//
// Offline mode (--replay IN --filter K --out OUT): runs as fast as it can and writes, for each
// 8 kHz sample, what filter[K] shows (lb, lb·in, through the DSP's counts and full scales).
//
// Exit status: 0 done, 1 runtime failure, 2 usage: a bad option or bad input (the message names
// the file/line/field).
#include <sys/mman.h>
#include <sys/prctl.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <optional>
#include <vector>

#include "cli/cli.hpp"
#include "io/jr3/csv_replay.hpp"
#include "io/jr3/dsp_emulator.hpp"
#include "io/jr3/dsp_script.hpp"
#include "io/jr3/mapping.hpp"
#include "io/jr3/reader.hpp"
#include "rt/core/periodic_loop.hpp"
#include "rt/core/realtime_thread.hpp"
#include "rt/core/sim_clock.hpp"

namespace {

std::atomic<bool> g_stop{false};
// On the simulated clock the loop may sleep until the master advances, which a dead master
// never does; so there the handler unlinks the segment itself and leaves at once.
std::atomic<bool> g_exit_from_handler{false};
char g_shm_name[256] = {};
extern "C" void on_signal(int) {
  if (g_exit_from_handler.load()) {
    ::shm_unlink(g_shm_name);
    ::_exit(0);
  }
  g_stop.store(true);
}

struct Options {
  std::string shm;
  std::string sim_clock;
  std::string script;
  std::string replay;
  std::string out;
  std::vector<double> constant;
  int filter = -1;
  double rate_hz = 8000;
  std::uint64_t samples = 0;
  int cpu = -1;
  int priority = 0;
};

int run_offline(const Options& o) {
  const rac::jr3::CsvReplay replay(o.replay);
  std::vector<std::uint32_t> words(rac::jr3::kDataAreaWords);
  const rac::jr3::DataArea area(words.data());
  rac::jr3::DspEmulator dsp(area);
  rac::jr3::Reader reader(area);
  std::vector<rac::jr3::TimedWrench> rows;
  rows.reserve(replay.samples());
  rac::jr3::FilterReading r;
  for (std::size_t n = 0; n < replay.samples(); ++n) {
    dsp.step(replay.at(n));
    if (!reader.read_filter(o.filter, r)) {
      std::cerr << "jr3sim: internal error: torn read in offline mode\n";
      return 2;
    }
    rac::jr3::TimedWrench row;
    row.t = replay.time_of(n);
    row.wrench = r.wrench;
    rows.push_back(row);
  }
  rac::jr3::write_wrench_csv(o.out, rows);
  return 0;
}

struct LiveSource {
  rac::jr3::ScriptRunner script;
  std::optional<rac::jr3::CsvReplay> replay;
  rac::jr3::Wrench next(rac::jr3::DspEmulator& dsp) {
    rac::jr3::Wrench raw = script.next(dsp);
    if (replay) raw += replay->at((script.sample() - 1) % replay->samples());
    return raw;
  }
};

LiveSource make_source(const Options& o) {
  rac::jr3::Wrench level = rac::jr3::Wrench::Zero();
  for (std::size_t i = 0; i < o.constant.size(); ++i) level[static_cast<int>(i)] = o.constant[i];
  std::vector<rac::jr3::ScriptEvent> events;
  if (!o.script.empty()) events = rac::jr3::load_script(o.script);
  LiveSource s{rac::jr3::ScriptRunner(std::move(events), level), std::nullopt};
  if (!o.replay.empty()) s.replay.emplace(o.replay);
  return s;
}

// One DSP sample per period until a stop condition.
void run_loop(rac::rt::Clock& clock, const Options& o, rac::jr3::DspEmulator& dsp,
              LiveSource& src) {
  const auto done = [&] {
    return g_stop.load(std::memory_order_relaxed) || src.script.ended() ||
           (o.samples != 0 && dsp.steps() >= o.samples);
  };
  if (o.rate_hz <= 0) {
    while (!done()) dsp.step(src.next(dsp));
    return;
  }
  rac::rt::PeriodicLoop loop(clock, static_cast<rac::rt::Nanos>(1e9 / o.rate_hz));
  while (!done() && loop.wait_for_next_cycle()) {
    dsp.step(src.next(dsp));
    loop.end_cycle();
  }
}

int run_live(const Options& o) {
  LiveSource src = make_source(o);
  std::optional<rac::rt::SimClock> sim;
  if (!o.sim_clock.empty()) sim.emplace(rac::rt::SimClock::open(o.sim_clock));
  rac::jr3::MappedArea mapped = rac::jr3::create_sim_area(o.shm);
  std::snprintf(g_shm_name, sizeof g_shm_name, "%s", o.shm.c_str());
  g_exit_from_handler.store(sim.has_value());
  ::prctl(PR_SET_PDEATHSIG, SIGTERM);  // a simulator never outlives the process that started it
  rac::jr3::DspEmulator dsp(mapped.area);
  if (o.cpu >= 0 || o.priority > 0) {
    const auto report = rac::rt::configure_current_thread({"jr3sim", o.cpu, o.priority, 64 * 1024});
    if (!report.realtime()) rac::rt::note_rt_fallback(report.scheduler.reason);
  }
  std::printf("jr3sim: %s ready, rate %.0f Hz, clock %s\n", o.shm.c_str(), o.rate_hz,
              sim ? "sim" : "real");
  std::fflush(stdout);
  if (sim) {
    const auto registration = sim->register_thread();
    run_loop(*sim, o, dsp, src);
  } else {
    run_loop(rac::rt::real_clock(), o, dsp, src);
  }
  std::printf("jr3sim: %s stopped after %llu samples\n", o.shm.c_str(),
              static_cast<unsigned long long>(dsp.samples()));
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"jr3sim - the simulated JR3 receiver DSP (shared memory, 8 kHz)"};
  rac::cli::prepare(app, "jr3sim");
  app.add_option("--shm", o.shm, "live mode: create this POSIX shm data area (\"/name\")");
  app.add_option("--sim-clock", o.sim_clock,
                 "pace on this lock-step SimClock instead of real time");
  app.add_option("--script", o.script, "scripted input and faults (see io/jr3/dsp_script.hpp)");
  app.add_option("--replay", o.replay,
                 "CSV of raw samples: t,fx,fy,fz,mx,my,mz (any rate) or a recording of rac "
                 "(format: io/jr3/csv_replay.hpp)");
  app.add_option("--constant", o.constant, "constant raw level fx fy fz mx my mz")->expected(6);
  app.add_option("--filter", o.filter, "offline: the filter to write (0..6)")
      ->check(CLI::Range(0, 6));
  app.add_option("--out", o.out, "offline: output CSV");
  app.add_option("--rate", o.rate_hz, "live: sample rate [Hz] (0: as fast as possible)")
      ->check(CLI::Range(0.0, 100000.0));
  app.add_option("--samples", o.samples, "live: stop after this many steps (0: run until told)");
  app.add_option("--cpu", o.cpu, "live: pin to this CPU")->check(CLI::Range(-1, 1023));
  app.add_option("--priority", o.priority, "live: SCHED_FIFO priority (0: normal)")
      ->check(CLI::Range(0, 99));
  RAC_CLI_PARSE(app, argc, argv);

  const bool offline = !o.out.empty();
  if (offline && (o.replay.empty() || o.filter < 0)) {
    std::cerr << "jr3sim: --out needs --replay IN.csv and --filter K\n";
    return rac::cli::kUsage;
  }
  if (!offline && o.shm.empty()) {
    std::cerr << "jr3sim: give --shm NAME (live) or --replay IN --filter K --out OUT (offline)\n";
    return rac::cli::kUsage;
  }
  if (!o.sim_clock.empty() && o.rate_hz <= 0) {
    std::cerr << "jr3sim: --rate 0 (free run) cannot be paced by --sim-clock\n";
    return rac::cli::kUsage;
  }
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
  try {
    return offline ? run_offline(o) : run_live(o);
  } catch (const rac::jr3::CsvError& e) {
    std::cerr << "jr3sim: " << e.what() << "\n";
    return rac::cli::kUsage;
  } catch (const rac::jr3::ScriptError& e) {
    std::cerr << "jr3sim: " << e.what() << "\n";
    return rac::cli::kUsage;
  } catch (const std::exception& e) {
    std::cerr << "jr3sim: " << e.what() << "\n";
    return rac::cli::kFailure;
  }
}
