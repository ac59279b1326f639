// rac-latency: cyclictest's method applied to our own periodic loop.
//
// Runs the sampler-rate loop for a while, doing the sampler's per-cycle work each period,
// and reports the wake-up latency (actual - planned start) as cyclictest does, plus overruns
// and work time. Without RT privileges it still runs, and says so.
//
// The per-cycle work is the real rac::cell::Sampler::step() against a JR3 data area that
// rac-latency creates (memory it owns, the card's layout) and fills with a DspEmulator fed a
// slowly varying contact wrench. The DSP step runs after end_cycle(), so work_time is the
// sampler's cycle alone (the card's DSP is not the host's work); its cost is reported apart.
#include <CLI/CLI.hpp>
#include <atomic>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <thread>
#include <vector>

#include "cli/cli.hpp"
#include "io/jr3/dsp_emulator.hpp"
#include "rt/cell/sampler/sampler.hpp"
#include "rt/core/clock.hpp"
#include "rt/core/latency_histogram.hpp"
#include "rt/core/periodic_loop.hpp"
#include "rt/core/realtime_thread.hpp"

namespace {

struct Options {
  double rate_hz = 8000;
  double seconds = 10;
  int cpu = -1;
  int priority = 80;
  std::string json_path;
};

// The JR3 side of the run: the region, its simulated DSP and the sampler reading it.
struct Jr3Workload {
  std::vector<std::uint32_t> words = std::vector<std::uint32_t>(rac::jr3::kDataAreaWords);
  rac::jr3::DspEmulator dsp{rac::jr3::DataArea(words.data())};
  rac::cell::Sampler sampler{rac::jr3::DataArea(words.data()), rac::cell::SamplerConfig{}};
  rac::rt::LatencyHistogram dsp_time;
  std::uint64_t n = 0;
  std::uint64_t faults = 0;

  // After the cycle: the DSP's next sample and the telemetry drain (another thread's job in
  // the controller; done here so the ring never fills).
  void after_cycle(rac::rt::Clock& clock) noexcept {
    const rac::rt::Nanos t0 = clock.now();
    const double s = static_cast<double>(n++ % 8000) / 8000.0;
    rac::jr3::Wrench w;
    w << 1.0 + s, -0.5, 4.0 - s, 0.2, -0.1 * s, 0.05;
    dsp.step(w);
    dsp_time.record(clock.now() - t0);
    while (sampler.telemetry().try_pop()) {
    }
  }
};

std::string report_json(const Options& o, const rac::rt::PeriodicLoop& loop,
                        const rac::rt::SetupReport& setup, bool mlocked, const Jr3Workload& jr3) {
  const auto wake = loop.wakeup_latency().summary();
  const auto work = loop.work_time().summary();
  return std::string("{\"rate_hz\":") + std::to_string(o.rate_hz) +
         ",\"seconds\":" + std::to_string(o.seconds) +
         ",\"cycles\":" + std::to_string(loop.cycles()) +
         ",\"overruns\":" + std::to_string(loop.overruns()) +
         ",\"skipped_periods\":" + std::to_string(loop.skipped_periods()) +
         ",\"clock\":\"real\",\"sched_fifo\":" +
         (setup.realtime() && o.priority > 0 ? "true" : "false") +
         ",\"priority\":" + std::to_string(o.priority) + ",\"cpu\":" + std::to_string(o.cpu) +
         ",\"mlockall\":" + (mlocked ? "true" : "false") +
         ",\"wakeup_latency_us\":" + wake.to_json() + ",\"work_time_us\":" + work.to_json() +
         ",\"work\":\"jr3 sampler step (filter 3)\",\"sampler_cycles\":" +
         std::to_string(jr3.sampler.cycles()) +
         ",\"sensor_fault_cycles\":" + std::to_string(jr3.faults) +
         ",\"dsp_emulation_us\":" + jr3.dsp_time.summary().to_json() + "}";
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"rac-latency - wake-up latency of RAC's periodic loop (cyclictest's method)"};
  rac::cli::prepare(app, "rac-latency");
  app.add_option("--rate", o.rate_hz, "loop rate [Hz]")->check(CLI::Range(1.0, 100000.0));
  app.add_option("--seconds", o.seconds, "run time [s]")->check(CLI::Range(0.01, 86400.0));
  app.add_option("--cpu", o.cpu, "pin to this CPU (-1: no pinning)")->check(CLI::Range(-1, 1023));
  app.add_option("--priority", o.priority, "SCHED_FIFO priority (0: normal scheduling)")
      ->check(CLI::Range(0, 99));
  app.add_option("--json", o.json_path, "write the report as JSON to this file");
  RAC_CLI_PARSE(app, argc, argv);

  const bool mlocked = rac::rt::lock_memory().ok;
  rac::rt::SetupReport setup;
  auto& clock = rac::rt::real_clock();
  const auto period = static_cast<rac::rt::Nanos>(1e9 / o.rate_hz);
  std::optional<rac::rt::PeriodicLoop> loop_storage;  // built on the loop's own thread
  std::atomic<bool> stop{false};
  Jr3Workload jr3;
  jr3.after_cycle(clock);  // the first sample is in place before the first cycle
  {
    rac::rt::RtThread thread;
    thread.start({"rac-latency", o.cpu, o.priority, 64 * 1024}, [&] {
      const auto end = clock.now() + static_cast<rac::rt::Nanos>(o.seconds * 1e9);
      auto& loop = loop_storage.emplace(clock, period);
      while (!stop.load(std::memory_order_acquire) && loop.wait_for_next_cycle()) {
        const auto& sample = jr3.sampler.step(loop.cycle_start());
        if (sample.has(rac::cell::sample_flag::kSensorFault)) ++jr3.faults;
        if (loop.cycle_start() >= end) stop.store(true, std::memory_order_release);
        loop.end_cycle();
        jr3.after_cycle(clock);
      }
    });
    setup = thread.report();
  }
  const auto& loop = *loop_storage;
  if (!setup.realtime()) {
    std::cout << "note: running without SCHED_FIFO (" << setup.scheduler.reason
              << "): figures show normal scheduling\n";
  }
  const auto wake = loop.wakeup_latency().summary();
  std::printf("rac-latency: rate=%.0f Hz cycles=%llu overruns=%llu clock=real sched_fifo=%s\n",
              o.rate_hz, static_cast<unsigned long long>(loop.cycles()),
              static_cast<unsigned long long>(loop.overruns()),
              setup.realtime() && o.priority > 0 ? "yes" : "no");
  std::printf("wakeup latency: %s\n", wake.to_text().c_str());
  std::printf("work time:      %s (jr3 sampler step)\n",
              loop.work_time().summary().to_text().c_str());
  std::printf("dsp emulation:  %s (outside the work time)\n",
              jr3.dsp_time.summary().to_text().c_str());
  if (!o.json_path.empty()) {
    std::ofstream out(o.json_path);
    out << report_json(o, loop, setup, mlocked, jr3) << "\n";
    if (!out) {
      std::cerr << "rac-latency: cannot write " << o.json_path << "\n";
      return 1;
    }
  }
  return 0;
}
