#pragma once
// RAC's configuration: every parameter of the controller, read from one TOML file
// (config/rac.toml documents each key). Invalid values are rejected at start with the key and
// the reason; nothing is clamped silently.
#include <filesystem>
#include <string>

#include "rt/cell/config/toml_reader.hpp"
#include "rt/cell/safety/motion_envelope.hpp"

namespace rac::cell {

struct ThreadsConfig {
  int sampler_cpu = 0;
  int sampler_priority = 80;
  int alter_cpu = 1;
  int alter_priority = 90;
  int nnc_cpu = 0;
  int nnc_priority = 0;  // 0: normal scheduling
  bool lock_memory = true;
};

struct SensorConfig {
  std::string source = "sim";  // sim | pci
  std::string pci_device = "0000:03:00.0";
  int filter = 3;  // JR3 filter index (3 = 31.25 Hz at 8 kHz)
  double rate_hz = 8000;
  double sim_rate_hz = 1000;      // sampler rate on the lock-step simulated clock
  double force_limit_lb = 15;     // any force component
  double moment_limit_lbin = 15;  // any moment component
  int stale_cycles = 40;
  double settle_s = 0.5;
  double window_s = 0.032;
  bool adaptive_settle = false;
  double steady_spread_lb = 0.05;
  double steady_span_s = 0.1;  // adaptive settle looks this long (a period of the 10 Hz mode)
  double bias_drift_warn_lb = 0.25;
};

struct AlterConfig {
  std::string device = "/dev/rac_alter";
  int baud = 38400;
  double period_ms = 28;
  double near_miss_fraction = 0.5;
  double max_linear_mm = 1.0;  // per-cycle clamp
  double max_angular_deg = 1.0;
  // The lines to a simulated cell: "socket" cables, or "pty" pairs, whose delivery a loaded
  // machine delays in a kernel worker (io/val/serial_line.hpp). Not used with real hardware.
  std::string simulator_wire = "socket";
};

struct SupervisorConfig {
  std::string device = "/dev/rac_supervisor";
  int baud = 9600;
  double timeout_s = 2.0;
};

struct InsertionConfig {
  double end_depth_mm = 12;
  double start_height_mm = 8;
  int max_steps = 400;
  int oscillation_steps = 16;
  double free_space_lb = 0.5;
};

struct NncConfig {
  std::string profile = "original";
  std::string kb = "kb/pkb_chamfered.csv";
  std::string ekb_file = "ekb.kb";  // where the EKB is saved after every accepted pattern
};

struct ConsoleConfig {
  std::string socket;  // "" = $XDG_RUNTIME_DIR/rac/console.sock or /run/rac/console.sock
  int tcp_port = 0;    // 0 = no TCP listener; else loopback only, with `token`
  std::string token;
};

/// The cell desk (rt/cell/desk): a read-only browser view, off unless `listen` is set.
struct DeskConfig {
  std::string listen;  // "" = off; "[ADDR:]PORT" (127.0.0.1 when only a port)
  std::string token;   // needed for insert/campaign/reset from the page, and any non-loopback bind
};

struct TelemetryConfig {
  std::string dir = "rac-out";
};

struct RacConfig {
  ThreadsConfig threads;
  SensorConfig sensor;
  AlterConfig alter;
  SupervisorConfig supervisor;
  InsertionConfig insertion;
  NncConfig nnc;
  ConsoleConfig console;
  DeskConfig desk;
  TelemetryConfig telemetry;
  EnvelopeConfig envelope;  // [envelope]: the workspace box around each start pose
};

/// Reads and validates `file`. @throw ConfigError "FILE: section.key: reason"
RacConfig load_rac_config(const std::filesystem::path& file);

/// The configuration directory: `explicit_dir` if given, else ./config when it holds
/// rac.toml, else the installed one next to the executable (PREFIX/etc/rac, /etc/rac for
/// /usr; cli/install_paths.hpp), else (build tree only) the source tree's config/.
/// @throw ConfigError when none exists.
std::filesystem::path find_config_dir(const std::string& explicit_dir);

}  // namespace rac::cell
