// Host turnaround of the ALTER scheduler against valsim as its own process.
//
//   rac-bench-alter-turnaround [--cycles 20000] [--period-ms 2] [--baud 460800] [--no-wire-time]
//                              [--priority 80] [--valsim-priority 70] [--cpu N] [--valsim-cpu N]
//
// Runs one ALTER session of --cycles cycles with a motion command pending in every cycle and
// prints the host budget, the turnaround and full-cycle percentiles, the deadline counts and
// VAL's own counts (late, repeats, aborts) as one JSON object. valsim runs with
// --never-abort so that every late reply of the run is counted. VAL's late count includes
// the pty's own delivery delay (the kernel moves pty bytes in a workqueue), which the host's
// turnaround (last request byte read -> last reply byte written) cannot see. Run it idle and under
// `stress-ng --cpu 2` (scripts or by hand); the target is p99.9 < 200 us and zero late.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "io/val/sim/valsim_process.hpp"
#include "io/val/supervisor_terminal.hpp"
#include "io/val/val_error.hpp"
#include "rt/cell/alter/alter_scheduler.hpp"

int main(int argc, char** argv) {
  CLI::App app{"rac-bench-alter-turnaround - ALTER host turnaround against valsim"};
  long cycles = 20000;
  double period_ms = 2.0;
  int baud = 460800, priority = 80, valsim_priority = 70, cpu = -1, valsim_cpu = -1;
  bool no_wire_time = false;
  app.add_option("--cycles", cycles, "ALTER cycles")->check(CLI::Range(10L, 10000000L));
  app.add_option("--period-ms", period_ms, "ALTER period [ms]")->check(CLI::Range(1.0, 1000.0));
  app.add_option("--baud", baud, "ALTER baud")->check(CLI::Range(1200, 4000000));
  app.add_flag("--no-wire-time", no_wire_time, "valsim models no wire time");
  app.add_option("--priority", priority, "SCHED_FIFO priority of the ALTER thread (0: normal)");
  app.add_option("--valsim-priority", valsim_priority, "SCHED_FIFO priority of valsim (0: normal)");
  app.add_option("--cpu", cpu, "CPU of the ALTER thread (-1: any)");
  app.add_option("--valsim-cpu", valsim_cpu, "CPU of valsim (-1: any)");
  CLI11_PARSE(app, argc, argv);
  using namespace rac;
  try {
    const auto dir = std::filesystem::read_symlink("/proc/self/exe").parent_path();
    std::vector<std::string> args{"--period-ms",
                                  std::to_string(period_ms),
                                  "--baud",
                                  std::to_string(baud),
                                  "--priority",
                                  std::to_string(valsim_priority),
                                  "--calibrated",
                                  "--cpu",
                                  std::to_string(valsim_cpu)};
    if (no_wire_time) args.push_back("--no-wire-time");
    args.push_back("--never-abort");  // count every late reply over the whole run
    const std::string history = "/tmp/rac-bench-alter-" + std::to_string(::getpid()) + ".csv";
    val::ValsimProcess valsim(dir / "valsim", args, history);
    val::SerialLine alter = val::SerialLine::open({valsim.alter_line(), baud});
    val::SupervisorTerminal terminal(val::SerialLine::open({valsim.supervisor_line(), 9600}));

    cell::AlterSchedulerConfig config;
    config.timing = {rt::from_millis(period_ms), no_wire_time ? 0 : baud};
    rt::SpscChannel<cell::MotionCommand> commands(1024);
    rt::SpscChannel<cell::MotionCompletion> completions(4096);
    rt::Mailbox<cell::LinkStatus> status;
    rt::SpscChannel<cell::LinkEvent> events(1 << 16);
    cell::AlterScheduler sched(config, alter, rt::real_clock(), commands, completions, status,
                               &events);
    std::uint64_t silences = 0;
    const rt::SetupReport setup = sched.start({"rac-alter", cpu, priority, 64 * 1024});
    std::fprintf(stderr, "%s\nALTER thread: %s\n", config.timing.describe().c_str(),
                 setup.to_text().c_str());

    std::uint64_t next = 1;
    auto top_up = [&] {
      while (commands.size_approx() < 512 &&
             commands.try_push({next, {0.01, -0.01, 0.01, 0, 0, 0}}))
        ++next;
      while (completions.try_pop()) {
      }
      while (auto e = events.try_pop()) silences += e->kind == cell::LinkEventKind::kSilence;
    };
    top_up();
    const val::SupervisorReply r = terminal.execute("EXECUTE ALTER, " + std::to_string(cycles));
    if (!r.ok) throw val::ValError("EXECUTE failed: " + r.text());
    const rt::Nanos poll = 20 * rt::kNanosPerMilli;
    // Until VAL ends or aborts the session; a silence report (the pty delayed a request by
    // more than 2.5 periods) is counted, not an end.
    auto running = [&] {
      const cell::LinkState st = status.read().state;
      return st == cell::LinkState::kActive || st == cell::LinkState::kSilent;
    };
    for (long waited = 0; running(); ++waited) {
      (void)rt::real_clock().sleep_until(rt::real_clock().now() + poll);
      top_up();
      if (waited * poll > cycles * rt::from_millis(period_ms) * 2 + rt::kNanosPerSecond * 5) break;
    }
    sched.stop();
    const long long val_late = valsim.status_value("late");
    const long long val_repeats = valsim.status_value("repeats");
    const long long val_aborts = valsim.status_value("aborts");
    const long long val_late_starts = valsim.status_value("late_starts");
    (void)valsim.quit();
    std::filesystem::remove(history);
    const cell::LinkStatus s = status.read();
    std::printf(
        "{\"period_ms\":%.3f,\"baud\":%d,\"wire_time\":%s,\"host_budget_us\":%.1f,\"cycles\":%llu,"
        "\"state\":\"%s\",\"turnaround_us\":%s,\"full_cycle_us\":%s,\"met\":%llu,\"near_misses\":%"
        "llu,"
        "\"late\":%llu,\"repeated\":%llu,\"val_late\":%lld,\"val_repeats\":%lld,\"val_aborts\":%"
        "lld,\"val_late_starts\":%lld,\"host_silence_reports\":%llu,"
        "\"alter_thread_realtime\":%s}\n",
        period_ms, baud, no_wire_time ? "false" : "true", rt::to_micros(sched.host_budget()),
        static_cast<unsigned long long>(s.requests), std::string(cell::to_string(s.state)).c_str(),
        sched.monitor().used().summary().to_json().c_str(),
        sched.full_cycle().summary().to_json().c_str(),
        static_cast<unsigned long long>(sched.monitor().met()),
        static_cast<unsigned long long>(sched.monitor().near_misses()),
        static_cast<unsigned long long>(sched.monitor().missed()),
        static_cast<unsigned long long>(s.repeated), val_late, val_repeats, val_aborts,
        val_late_starts, static_cast<unsigned long long>(silences),
        setup.realtime() ? "true" : "false");
  } catch (const std::exception& e) {
    std::cerr << "rac-bench-alter-turnaround: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
