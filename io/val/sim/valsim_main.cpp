// valsim: the simulated VAL II controller as its own process (robot side of both lines).
//
//   valsim [--alter PATH --supervisor PATH] [--wire socket|pty] [--period-ms 28] [--baud 38400]
//          [--no-wire-time] [--fault squeeze@12:20 ...] [--history FILE] [--calibrated]
//          [--cpu N --priority P]
//
// Without --alter/--supervisor it creates two lines - socket cables (the default: prompt under
// load, see SocketCable) or pty pairs (--wire pty) - and prints, before anything else,
//   ALTER_LINE unix:@rac-alter-... (or /dev/pts/N)
//   SUPERVISOR_LINE unix:@rac-supervisor-... (or /dev/pts/M)
// for the host to open. stdin takes the same commands as the supervisor line (plus FAULT and
// QUIT); each reply ends with a line ".". Events go to stderr.
#include <CLI/CLI.hpp>
#include <csignal>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>

#include "cli/cli.hpp"
#include "io/val/sim/val_simulator.hpp"
#include "io/val/val_error.hpp"
#include "rt/core/realtime_thread.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

void write_history(const std::string& path, const std::vector<rac::val::AppliedReply>& history) {
  std::ofstream out(path);
  if (!out) throw rac::val::ConfigError("--history " + path + ": cannot open for writing");
  out << "session,cycle,seq,flags,dx,dy,dz,drx,dry,drz\n";
  char buf[256];
  for (const auto& h : history) {
    const auto& v = h.values;
    std::snprintf(buf, sizeof buf, "%llu,%llu,%u,%u,%.2f,%.2f,%.2f,%.2f,%.2f,%.2f\n",
                  static_cast<unsigned long long>(h.session),
                  static_cast<unsigned long long>(h.cycle), h.seq, h.flags, v.dx, v.dy, v.dz, v.drx,
                  v.dry, v.drz);
    out << buf;
  }
}

const char* describe(rac::val::CycleResult r) {
  using rac::val::CycleResult;
  switch (r) {
    case CycleResult::kAborted:
      return "aborted";
    case CycleResult::kEnded:
      return "NOALTER (program done)";
    case CycleResult::kLineBroken:
      return "ALTER line closed";
    default:
      return nullptr;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "valsim - the simulated VAL II controller (robot side of the ALTER and supervisor lines)"};
  rac::cli::prepare(app, "valsim");
  std::string alter_path, supervisor_path, history_path;
  double period_ms = 28.0;
  int baud = rac::val::kDefaultAlterBaud;
  int supervisor_baud = rac::val::kDefaultSupervisorBaud;
  bool no_wire_time = false, calibrated = false;
  double ack_timeout_ms = 500.0;
  std::vector<std::string> fault_specs;
  int cpu = -1, priority = 0;
  std::string wire = "socket";
  app.add_option("--alter", alter_path,
                 "robot side of the ALTER line (default: create one, see --wire)");
  app.add_option("--supervisor", supervisor_path,
                 "robot side of the supervisor line (default: create one, see --wire)");
  app.add_option("--wire", wire,
                 "lines created: socket (a Unix socket cable, prompt under load) or pty")
      ->check(CLI::IsMember({"socket", "pty"}))
      ->capture_default_str();
  app.add_option("--period-ms", period_ms, "ALTER period [ms]")->check(CLI::Range(1.0, 1000.0));
  app.add_option("--baud", baud, "ALTER line baud rate")->check(CLI::Range(1200, 4000000));
  app.add_option("--supervisor-baud", supervisor_baud, "supervisor line baud rate")
      ->check(CLI::Range(1200, 4000000));
  app.add_flag("--no-wire-time", no_wire_time, "do not model wire time (stress runs)");
  bool never_abort = false;
  app.add_flag("--never-abort", never_abort, "count late replies but never abort (stress runs)");
  app.add_option("--ack-timeout-ms", ack_timeout_ms, "ALTER handshake timeout [ms]")
      ->check(CLI::Range(1.0, 60000.0));
  app.add_option("--fault", fault_specs,
                 "fault to inject, kind@cycle[:arg] (repeatable; see fault_plan.hpp)");
  app.add_option("--history", history_path, "write every applied reply to this CSV file at exit");
  app.add_flag("--calibrated", calibrated, "start calibrated (no CALIBRATE needed)");
  app.add_option("--cpu", cpu, "pin the simulator to this CPU");
  app.add_option("--priority", priority, "SCHED_FIFO priority (0: normal)")
      ->check(CLI::Range(0, 99));
  RAC_CLI_PARSE(app, argc, argv);

  try {
    rac::val::ValSimConfig config;
    config.alter.period = rac::rt::from_millis(period_ms);
    config.alter.baud = no_wire_time ? 0 : baud;
    config.ack_timeout = rac::rt::from_millis(ack_timeout_ms);
    config.never_abort = never_abort;
    std::optional<rac::val::PtyPair> alter_pty, supervisor_pty;
    // The robot's end of a line: the device given, else a new socket cable or pty pair.
    auto robot_end = [&](const std::string& device, int line_baud, const char* stem,
                         std::optional<rac::val::PtyPair>& pty, std::string& host_path) {
      if (!device.empty()) return rac::val::SerialLine::open({device, line_baud});
      if (wire == "pty") {
        pty.emplace();
        host_path = pty->slave_path();
        return pty->take_master();
      }
      rac::val::SocketCable cable(stem);
      host_path = cable.path();
      return cable.take_end();
    };
    std::string alter_host, supervisor_host;
    rac::val::SerialLine alter_line = robot_end(alter_path, baud, "alter", alter_pty, alter_host);
    rac::val::SerialLine supervisor_line =
        robot_end(supervisor_path, supervisor_baud, "supervisor", supervisor_pty, supervisor_host);
    if (!alter_host.empty()) std::cout << "ALTER_LINE " << alter_host << "\n";
    if (!supervisor_host.empty()) std::cout << "SUPERVISOR_LINE " << supervisor_host << "\n";
    std::cout << config.alter.describe() << std::endl;

    rac::val::ValSimulator sim(config, std::move(alter_line), std::move(supervisor_line),
                               rac::rt::real_clock(), rac::val::TimingMode::kRealTime);
    for (const auto& spec : fault_specs) sim.add_fault(rac::val::parse_fault(spec));
    if (calibrated) (void)sim.execute("CALIBRATE");
    sim.set_control(0, 1);
    if (cpu >= 0 || priority > 0) {
      const auto report = rac::rt::configure_current_thread({"valsim", cpu, priority, 64 * 1024});
      if (!report.realtime()) rac::rt::note_rt_fallback(report.to_text());
    }
    std::signal(SIGTERM, on_signal);
    std::signal(SIGINT, on_signal);
    std::signal(SIGPIPE, SIG_IGN);
    while (g_stop == 0 && !sim.quit_requested()) {
      if (!sim.alter_active()) {
        sim.service(20 * rac::rt::kNanosPerMilli);
        continue;
      }
      const rac::val::CycleResult result = sim.run_cycle();
      if (const char* what = describe(result)) {
        std::cerr << "valsim: ALTER " << what << " at cycle " << sim.stats().cycles << "\n";
      }
      if ((result == rac::val::CycleResult::kLate || result == rac::val::CycleResult::kAborted) &&
          !never_abort) {
        const auto& t = sim.last_cycle_timing();
        std::fprintf(stderr,
                     "valsim: cycle %llu late: request written %.3f ms, reply read %.3f ms, "
                     "arrived %.3f ms, deadline %.3f ms after t0\n",
                     static_cast<unsigned long long>(sim.stats().cycles),
                     rac::rt::to_millis(t.request_written), rac::rt::to_millis(t.reply_read),
                     rac::rt::to_millis(t.reply_arrival), rac::rt::to_millis(t.deadline));
      }
    }
    std::cout << sim.status_line() << std::endl;
    if (!history_path.empty()) write_history(history_path, sim.history());
  } catch (const std::exception& e) {
    std::cerr << "valsim: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
