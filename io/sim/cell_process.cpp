#include "io/sim/cell_process.hpp"

#include <poll.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <optional>
#include <thread>

#include "io/jr3/dsp_emulator.hpp"
#include "io/jr3/mapping.hpp"
#include "io/sim/cell_config.hpp"
#include "io/sim/simulated_cell.hpp"
#include "io/val/serial_line.hpp"
#include "io/val/sim/fault_plan.hpp"
#include "io/val/sim/val_simulator.hpp"
#include "rt/core/realtime_thread.hpp"
#include "rt/core/shared_memory.hpp"
#include "rt/core/sim_clock.hpp"

namespace rac::sim {
namespace {

volatile std::sig_atomic_t g_stop = 0;
void on_signal(int) { g_stop = 1; }

constexpr rt::Nanos kSamplePeriod = rt::kNanosPerSecond / 8000;  // 125 µs

// True once our standard input is at end of file (the parent is gone). Non-blocking.
bool parent_gone() {
  pollfd p{STDIN_FILENO, POLLIN, 0};
  if (::poll(&p, 1, 0) <= 0) return false;
  if ((p.revents & (POLLHUP | POLLERR | POLLNVAL)) != 0 && (p.revents & POLLIN) == 0) return true;
  char buf[256];
  return ::read(STDIN_FILENO, buf, sizeof buf) == 0;
}

bool should_stop(const val::ValSimulator& val) { return g_stop != 0 || val.quit_requested(); }

jr3::Wrench to_raw(const Wrench6& w) {
  jr3::Wrench r;
  for (int k = 0; k < 6; ++k) r[k] = w[k];
  return r;
}

// One 8 kHz sample: the SENSOR faults due now, then the DSP on the physics' raw reading.
void step_dsp(SimulatedCell& cell, jr3::DspEmulator& dsp) noexcept {
  cell.dsp_faults().before_sample(dsp);
  dsp.step(to_raw(cell.sample()));
}

void report_cycle(val::CycleResult r, const val::ValSimulator& val) {
  const char* what = nullptr;
  if (r == val::CycleResult::kAborted) what = "aborted";
  if (r == val::CycleResult::kEnded) what = "NOALTER (program done)";
  if (r == val::CycleResult::kLineBroken) what = "ALTER line closed";
  if (what != nullptr) {
    std::cerr << "cellsim: ALTER " << what << " at cycle " << val.stats().cycles << std::endl;
  }
  if (r == val::CycleResult::kApplied && val.last_cycle_timing().missed_reply_delay >= 0) {
    char line[200];
    std::snprintf(line, sizeof line,
                  "cellsim: the reply VAL missed came at cycle %llu, %.3f ms beyond the wire time "
                  "after its first request (host turnaround + transport)",
                  static_cast<unsigned long long>(val.stats().cycles),
                  rt::to_millis(val.last_cycle_timing().missed_reply_delay));
    std::cout << line << std::endl;
  }
  if (r == val::CycleResult::kLate) {
    // Who was late: VAL's own lateness is already taken off; what is left beyond the wire time
    // is the host's turnaround plus the transport (the host logs its turnaround for the cycle).
    const val::CycleTiming& t = val.last_cycle_timing();
    char line[200];
    if (t.reply_arrival < 0) {
      std::snprintf(line, sizeof line, "cellsim: late reply at cycle %llu: none by the deadline",
                    static_cast<unsigned long long>(val.stats().cycles));
    } else {
      std::snprintf(
          line, sizeof line,
          "cellsim: late reply at cycle %llu: %.3f ms beyond the wire time (host turnaround "
          "+ transport); VAL's own wake-up lag %.3f ms not charged",
          static_cast<unsigned long long>(val.stats().cycles), rt::to_millis(t.beyond_wire),
          rt::to_millis(t.own_lag));
    }
    std::cout << line << std::endl;  // to the campaign's cellsim.log
  }
}

// In real time the simulator stands in for hardware with hard timing of its own (VAL's 28 ms
// cycle, the DSP's 8 kHz): both threads ask for SCHED_FIFO, just below the controller's loop
// they feed, on that loop's CPU (the file comment says why). Without the privilege they run as
// they can (reported once on stderr, and visible in the controller's thread placement).
void report_setup(const rt::SetupReport& r, const char* thread) {
  if (!r.affinity.ok || !r.scheduler.ok)
    std::cerr << "cellsim: " << thread << ": " << r.to_text() << std::endl;
}

// Real time: VAL on this thread, the DSP on a sensor thread at 8 samples per millisecond.
void run_real(val::ValSimulator& val, SimulatedCell& cell, jr3::DspEmulator& dsp,
              const RunOptions& o) {
  report_setup(rt::configure_current_thread({"cellsim-val", o.val_cpu, o.val_priority}),
               "cellsim-val");
  std::atomic<bool> running{true};
  std::thread sensor([&] {
    report_setup(rt::configure_current_thread({"cellsim-jr3", o.dsp_cpu, o.dsp_priority}),
                 "cellsim-jr3");
    rt::Clock& clock = rt::real_clock();
    rt::Nanos next = clock.now();
    while (running.load(std::memory_order_relaxed)) {
      next += 8 * kSamplePeriod;
      if (!clock.sleep_until(next)) break;
      for (int i = 0; i < 8; ++i) step_dsp(cell, dsp);
    }
  });
  int polls = 0;
  while (!should_stop(val)) {
    if (++polls % 4 == 0 && parent_gone()) break;
    if (!val.alter_active()) {
      val.service(20 * rt::kNanosPerMilli);
      continue;
    }
    report_cycle(val.run_cycle(), val);
  }
  running = false;
  sensor.join();
}

// How many DSP samples the master may run before it must hand the clock over again: up to the
// next 1 ms supervisor poll, the next ALTER request, or the earliest participant's wake-up,
// whichever comes first (at least one). Every participant sleeps until at least the end of the
// batch, so none can observe the samples in between; batching them saves the futex round trip
// per 125 µs sample that otherwise dominates a lock-step campaign.
std::uint64_t samples_in_batch(const rt::SimClock& clock, rt::Nanos now, std::uint64_t tick,
                               std::optional<rt::Nanos> next_cycle) {
  std::uint64_t n = 8 - tick % 8;
  const auto limit = [&](rt::Nanos at) {
    const rt::Nanos ahead = at - now;
    const auto samples =
        ahead <= 0 ? 1 : static_cast<std::uint64_t>((ahead + kSamplePeriod - 1) / kSamplePeriod);
    n = std::min(n, samples);
  };
  if (const auto wake = clock.earliest_wake()) limit(*wake);
  if (next_cycle) limit(*next_cycle);
  return n;
}

// Waits until every lock-step participant sleeps until a later time, rank by rank, serving the
// supervisor line meanwhile: a participant's exchange (PARTS, PLACE, EXECUTE ALTER, FAULT ...)
// takes no simulated time, so a campaign comes out the same however long it takes in real time.
// @return false when the parent is gone (its participants will never sleep again).
bool wait_for_participants(rt::SimClock& clock, val::ValSimulator& val) {
  if (clock.participants() == 0) return true;
  // No real-time limit: a participant that is slow in real time (descheduled, in a long
  // fsync) is waited for; one whose process is gone is not (the parent check).
  rt::Nanos next_parent_check = rt::real_clock().now() + 100 * rt::kNanosPerMilli;
  do {  // one rank at a time (rt/core/sim_clock.hpp): producers before consumers
    while (!clock.wait_until_quiescent(rt::kNanosPerMilli)) {
      val.service(0);
      const rt::Nanos now = rt::real_clock().now();
      if (now > next_parent_check) {
        if (parent_gone()) return false;
        next_parent_check = now + 100 * rt::kNanosPerMilli;
      }
    }
  } while (clock.release_next_rank());
  return true;
}

// Lock-step: one thread masters the simulated clock, in batches of samples.
void run_lockstep(val::ValSimulator& val, SimulatedCell& cell, jr3::DspEmulator& dsp,
                  rt::SimClock& clock, rt::Nanos period, bool hold_until_joined) {
  rt::Nanos next_cycle = 0;
  std::uint64_t tick = 0;
  rt::Nanos real_next = rt::real_clock().now();
  bool held = hold_until_joined;
  while (!should_stop(val)) {
    if (held) {
      // Nothing runs on simulated time yet: serve the supervisor line in real time.
      if (clock.participants() == 0) {
        val.service(rt::kNanosPerMilli);
        if (parent_gone()) break;
        continue;
      }
      held = false;
    }
    // Every participant is asleep before anything happens at this instant: a thread woken at
    // the cycle time must post its command before VAL's request is answered, whatever the
    // machine's load (otherwise the increment slips a cycle on some runs and not on others).
    if (!wait_for_participants(clock, val)) break;
    const rt::Nanos now = clock.now();
    if (val.alter_active()) {
      if (now >= next_cycle) {
        report_cycle(val.run_cycle(), val);
        next_cycle = now + period;
      }
    } else {
      next_cycle = now;  // the next session's first request goes out at once
    }
    if (tick % 8 == 0) {
      val.service(0);
      if (tick % 800 == 0 && parent_gone()) break;
    }
    std::uint64_t batch = 1;
    if (clock.participants() == 0) {
      // Nobody waits on simulated time: let it follow real time, a millisecond at a time.
      if ((tick + 1) % 8 == 0) {
        real_next += 8 * kSamplePeriod;
        (void)rt::real_clock().sleep_until(real_next);
      }
    } else {
      real_next = rt::real_clock().now();
      batch = samples_in_batch(
          clock, now, tick,
          val.alter_active() ? std::optional<rt::Nanos>(next_cycle) : std::nullopt);
    }
    for (std::uint64_t i = 0; i < batch; ++i) step_dsp(cell, dsp);
    tick += batch;
    clock.advance_to(now + static_cast<rt::Nanos>(batch) * kSamplePeriod);
  }
  clock.shut_down();
}

}  // namespace

int run_cell(const RunOptions& o) {
  if (o.clock != "real" && o.clock != "sim") {
    throw ConfigError("--clock must be \"real\" or \"sim\", not \"" + o.clock + "\"");
  }
  const bool lockstep = o.clock == "sim";
  const CellConfig config = load_cell_config(o.config_dir);
  SimulatedCell cell(o.config_dir, o.parts, config, o.seed);
  cell.place(o.place[0], o.place[1], o.place[2]);

  std::optional<rt::SimClock> sim_clock;
  if (lockstep) {
    sim_clock.emplace(
        rt::SimClock::create(o.clock_shm.empty() ? rt::unique_shm_name("clock") : o.clock_shm));
  }
  rt::Clock& clock = lockstep ? static_cast<rt::Clock&>(*sim_clock) : rt::real_clock();

  const std::string jr3_name = o.jr3_shm.empty() ? rt::unique_shm_name("jr3") : o.jr3_shm;
  jr3::MappedArea area = jr3::create_sim_area(jr3_name);
  jr3::DspConfig dsp_config;
  dsp_config.noise_seed = static_cast<std::uint32_t>(o.seed * 7 + 5);
  jr3::DspEmulator dsp(area.area, dsp_config);

  // Both lines are socket cables unless --wire pty asks for the pty pairs (whose delivery a
  // loaded machine delays in a kernel worker: see SocketCable in io/val/serial_line.hpp).
  std::optional<val::PtyPair> alter_pty, supervisor_pty;
  std::optional<val::SocketCable> alter_cable, supervisor_cable;
  auto robot_end = [&o](std::optional<val::PtyPair>& pty, std::optional<val::SocketCable>& cable,
                        const char* stem) {
    if (o.wire == "pty") return pty.emplace().take_master();
    return cable.emplace(stem).take_end();
  };
  val::SerialLine alter_end = robot_end(alter_pty, alter_cable, "alter");
  val::SerialLine supervisor_end = robot_end(supervisor_pty, supervisor_cable, "supervisor");
  const std::string alter_path = alter_pty ? alter_pty->slave_path() : alter_cable->path();
  const std::string supervisor_path =
      supervisor_pty ? supervisor_pty->slave_path() : supervisor_cable->path();
  val::ValSimConfig vc;
  vc.alter.period = rt::from_millis(o.period_ms);
  vc.alter.baud = o.baud;
  vc.home = val::Pose{0.0, 0.0, config.start_height_mm, 0.0, 0.0, 0.0};
  val::ValSimulator val(vc, std::move(alter_end), std::move(supervisor_end), clock,
                        lockstep ? val::TimingMode::kLockStep : val::TimingMode::kRealTime);
  val.set_arm(&cell);
  // Lock-step: simulated time stands still while VAL waits for the host, however long that
  // takes in real time; the wait ends only when the host (our parent) is gone.
  val.set_peer_alive([] { return !parent_gone(); });
  val.set_command_hook([&cell, &val](std::string_view verb, std::string_view args) {
    return cell.command(verb, args, val.alter_active());
  });
  for (const auto& spec : o.faults) val.add_fault(val::parse_fault(spec));
  if (o.calibrated) (void)val.execute("CALIBRATE");

  std::signal(SIGTERM, on_signal);
  std::signal(SIGINT, on_signal);
  std::signal(SIGPIPE, SIG_IGN);
  if (lockstep) std::cout << "clock=" << sim_clock->name() << "\n";
  std::cout << "jr3=" << jr3_name << "\n"
            << "alter=" << alter_path << "\n"
            << "supervisor=" << supervisor_path << "\n"
            << "parts=" << o.parts << "\n"
            << vc.alter.describe() << "\n"
            << "ready" << std::endl;

  if (lockstep) {
    run_lockstep(val, cell, dsp, *sim_clock, vc.alter.period, o.hold_until_joined);
  } else {
    run_real(val, cell, dsp, o);
  }
  std::cout << val.status_line() << std::endl;
  if (cell.dropped_events() != 0) {
    std::cerr << "cellsim: " << cell.dropped_events() << " sensor events dropped" << std::endl;
  }
  return 0;
}

}  // namespace rac::sim
