#pragma once
// `cellsim run`: the whole simulated cell as one process.
//
// What it composes: the simulated VAL II controller (io/val/sim, both serial lines on pty
// pairs, its 28 ms ALTER rules and fault injection) with this cell's SimulatedCell as its arm
// and scenario commands; the JR3 DSP emulation (io/jr3) over POSIX shared memory, fed at 8 kHz
// by the sensor physics of the contact the arm makes.
//
// Contract with the controller (rt/cell/campaign/cellsim_process.hpp): after creating its
// links it prints, one per line, `clock=<shm>` (lock-step only), `jr3=<shm>`,
// `alter=<pty path>`, `supervisor=<pty path>`, then `ready`. It ends on SIGTERM/SIGINT, on
// QUIT on the supervisor line, or when its standard input reaches end of file (so it never
// outlives the process that started it).
//
// Time:
//  - real (--clock real): VAL paces its ALTER cycles on the real clock; a sensor thread steps
//    the DSP 8 samples per millisecond on the same clock.
//  - lock-step (--clock sim): cellsim creates and masters the SimClock. One thread advances
//    it one sensor sample (125 µs) at a time, once every registered participant waits; at each
//    ALTER cycle start it runs VAL's cycle (whose reply is awaited in real time while simulated
//    time stands still). The physics, the DSP and the controller see the same time. With no
//    participant registered, simulated time follows real time (nobody is waiting on it).
//
// Run-time sensor faults: the supervisor line's SENSOR command (FREEZE, SATURATE, DRIFT, CLEAR;
// io/sim/dsp_fault_injector.hpp) acts on this process's DSP, timed in its 8 kHz samples, so a
// freeze of 200 ms is 200 ms of simulated time in lock-step. VAL's own faults stay FAULT
// (io/val/sim/fault_plan.hpp).
//
// Fair witness (real clock): this VM can stop one virtual CPU for 5-36 ms. A real JR3 DSP
// never stalls, so the simulated one must not stall where the sampler does not: its thread
// runs on the sampler's CPU just below the sampler's priority (rac passes --dsp-cpu and
// --dsp-priority), so a stall of that CPU stops both together and the sampler never counts
// cycles without a sample it could have had. VAL likewise runs on the ALTER thread's CPU just
// below it, and knows its own wake-up lateness (io/val/sim/val_simulator.hpp: simulator lag
// is counted, never charged to the host).
//
// Threads: the main thread runs VAL (and the physics of each move); the sensor thread (real
// mode) owns the sensor physics and the DSP, fed through lock-free channels (move events and
// SENSOR faults). In lock-step the main thread does both.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace rac::sim {

struct RunOptions {
  std::filesystem::path config_dir;  ///< resolved configuration directory
  std::string parts = "circular-chamfered";
  std::uint64_t seed = 1;
  std::string clock = "real";  ///< "real" or "sim"
  std::string clock_shm;       ///< lock-step clock name ("" = a unique one)
  std::string jr3_shm;         ///< JR3 data area name ("" = a unique one)
  int baud = 38400;            ///< ALTER line (0 = no wire time)
  int supervisor_baud = 9600;
  double period_ms = 28.0;
  std::vector<std::string> faults;  ///< VAL fault specs (io/val/sim/fault_plan.hpp)
  bool calibrated = false;          ///< start calibrated (no CALIBRATE needed)
  bool hold_until_joined = false;   ///< sim clock: time stays at 0 until a participant joins
  /// Real clock: where the simulated hardware's threads run (-1: any CPU; priority 0: normal
  /// scheduling). The controller passes its sampler's CPU and a priority just below it for the
  /// DSP, its ALTER thread's CPU and a priority just below it for VAL (see run_real()).
  int dsp_cpu = -1;
  int dsp_priority = 60;
  int val_cpu = -1;
  int val_priority = 70;
  double place[3] = {0.0, 0.0, 0.0};
  std::string wire = "socket";  ///< the lines: "socket" cables or "pty" pairs
};

/// Runs the cell until stopped. @return the process exit code.
/// @throw ConfigError, rac::val errors, rt::SharedMemoryError on setup failures.
int run_cell(const RunOptions& options);

}  // namespace rac::sim
