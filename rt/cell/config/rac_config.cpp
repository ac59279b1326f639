#include "rt/cell/config/rac_config.hpp"

#include "cli/install_paths.hpp"

namespace rac::cell {
namespace {

void read_threads(TomlReader r, ThreadsConfig& c) {
  r.integer("sampler_cpu", c.sampler_cpu, -1, 1023);
  r.integer("sampler_priority", c.sampler_priority, 0, 99);
  r.integer("alter_cpu", c.alter_cpu, -1, 1023);
  r.integer("alter_priority", c.alter_priority, 0, 99);
  r.integer("nnc_cpu", c.nnc_cpu, -1, 1023);
  r.integer("nnc_priority", c.nnc_priority, 0, 99);
  r.boolean("lock_memory", c.lock_memory);
  r.reject_unknown_keys();
  if (c.alter_priority != 0 && c.alter_priority <= c.sampler_priority) {
    r.fail("alter_priority", "must be above sampler_priority (the ALTER deadline is the hard one)");
  }
}

void read_sensor(TomlReader r, SensorConfig& c) {
  r.text("source", c.source);
  if (c.source != "sim" && c.source != "pci") r.fail("source", "must be \"sim\" or \"pci\"");
  r.text("pci_device", c.pci_device);
  r.integer("filter", c.filter, 0, 6);
  r.number("rate_hz", c.rate_hz, 500, 8000);
  r.number("sim_rate_hz", c.sim_rate_hz, 500, 8000);
  r.number("force_limit_lb", c.force_limit_lb, 0.5, 25);
  r.number("moment_limit_lbin", c.moment_limit_lbin, 0.5, 50);
  r.integer("stale_cycles", c.stale_cycles, 2, 8000);
  r.number("settle_s", c.settle_s, 0.0, 10);
  r.number("window_s", c.window_s, 0.001, 1);
  r.boolean("adaptive_settle", c.adaptive_settle);
  r.number("steady_spread_lb", c.steady_spread_lb, 0.0, 5);
  r.number("steady_span_s", c.steady_span_s, 0.001, 2);
  r.number("bias_drift_warn_lb", c.bias_drift_warn_lb, 0.0, 10);
  r.reject_unknown_keys();
  // BRIEF: 300 ms transient + 28 ALTER + 32 filter + 2 sensor. Only the adaptive mode,
  // which proves the reading steady, may wait less.
  if (c.steady_span_s < c.window_s) {
    r.fail("steady_span_s", "must be at least window_s (the span holds the window)");
  }
  if (!c.adaptive_settle && c.settle_s < 0.362) {
    r.fail("settle_s",
           "must be at least 0.362 s (the settling budget) unless adaptive_settle = true");
  }
}

void read_alter(TomlReader r, AlterConfig& c) {
  r.text("device", c.device);
  r.integer("baud", c.baud, 1200, 921600);
  r.number("period_ms", c.period_ms, 1, 1000);
  r.number("near_miss_fraction", c.near_miss_fraction, 0.05, 1.0);
  // A clamp of 0 would send every increment as zero: the arm never moves and every insertion
  // times out. The floor is a quarter of the BRIEF's smallest step (0.4 mm, 0.2 deg).
  r.number("max_linear_mm", c.max_linear_mm, 0.1, 5);
  r.number("max_angular_deg", c.max_angular_deg, 0.05, 5);
  r.text("simulator_wire", c.simulator_wire);
  if (c.simulator_wire != "socket" && c.simulator_wire != "pty") {
    r.fail("simulator_wire", "must be \"socket\" or \"pty\", not \"" + c.simulator_wire + "\"");
  }
  r.reject_unknown_keys();
}

void read_supervisor(TomlReader r, SupervisorConfig& c) {
  r.text("device", c.device);
  r.integer("baud", c.baud, 1200, 921600);
  r.number("timeout_s", c.timeout_s, 0.05, 60);
  r.reject_unknown_keys();
}

void read_insertion(TomlReader r, InsertionConfig& c) {
  r.number("end_depth_mm", c.end_depth_mm, 0.5, 20);
  r.number("start_height_mm", c.start_height_mm, 0, 50);
  r.integer("max_steps", c.max_steps, 1, 100000);
  r.integer("oscillation_steps", c.oscillation_steps, 4, 10000);
  r.number("free_space_lb", c.free_space_lb, 0.0, 5);
  r.reject_unknown_keys();
}

void read_nnc(TomlReader r, NncConfig& c) {
  r.text("profile", c.profile);
  r.text("kb", c.kb);
  r.text("ekb_file", c.ekb_file);
  r.reject_unknown_keys();
  if (c.profile.empty()) r.fail("profile", "must not be empty");
  if (c.kb.empty()) r.fail("kb", "must not be empty");
  // The EKB is saved in the telemetry directory under this name: a plain file name, so a
  // value like "../../x" or "/etc/x" is caught here and not at the first save.
  const std::filesystem::path ekb(c.ekb_file);
  if (c.ekb_file.empty() || ekb.has_parent_path() || ekb.is_absolute() || c.ekb_file == "." ||
      c.ekb_file == ".." || c.ekb_file.find('/') != std::string::npos) {
    r.fail("ekb_file",
           "must be a plain file name in the telemetry directory (no '/', '..'), got \"" +
               c.ekb_file + "\"");
  }
}

void read_console(TomlReader r, ConsoleConfig& c) {
  r.text("socket", c.socket);
  r.integer("tcp_port", c.tcp_port, 0, 65535);
  r.text("token", c.token);
  r.reject_unknown_keys();
  if (c.tcp_port != 0 && c.token.size() < 16) {
    r.fail("token", "a TCP console needs a token of at least 16 characters");
  }
}

void read_envelope(TomlReader r, EnvelopeConfig& c) {
  r.number("lateral_mm", c.lateral_mm, 0.5, 500);
  r.number("up_mm", c.up_mm, 0.5, 500);
  r.number("down_mm", c.down_mm, 0.5, 500);
  r.number("rotation_deg", c.rotation_deg, 0.5, 180);
  r.reject_unknown_keys();
}

}  // namespace

RacConfig load_rac_config(const std::filesystem::path& file) {
  const toml::table root = parse_toml_file(file);
  TomlReader r(file, root);
  RacConfig c;
  read_threads(r.table("threads"), c.threads);
  read_sensor(r.table("sensor"), c.sensor);
  read_alter(r.table("alter"), c.alter);
  read_supervisor(r.table("supervisor"), c.supervisor);
  read_insertion(r.table("insertion"), c.insertion);
  read_nnc(r.table("nnc"), c.nnc);
  read_console(r.table("console"), c.console);
  TomlReader d = r.table("desk");
  d.text("listen", c.desk.listen);
  d.text("token", c.desk.token);
  d.reject_unknown_keys();
  if (!c.desk.token.empty() && c.desk.token.size() < 16) {
    d.fail("token", "a desk token needs at least 16 characters");
  }
  read_envelope(r.table("envelope"), c.envelope);
  TomlReader t = r.table("telemetry");
  t.text("dir", c.telemetry.dir);
  t.reject_unknown_keys();
  if (c.telemetry.dir.empty()) t.fail("dir", "must not be empty");
  r.reject_unknown_keys();
  return c;
}

std::filesystem::path find_config_dir(const std::string& explicit_dir) {
  if (!explicit_dir.empty()) {
    if (!std::filesystem::is_directory(explicit_dir)) {
      throw ConfigError("--config-dir " + explicit_dir + ": no such directory");
    }
    return explicit_dir;
  }
  if (std::filesystem::exists("config/rac.toml")) return "config";
  if (auto installed = cli::installed_config_dir("rac.toml")) return *installed;
  const std::filesystem::path source = RAC_SOURCE_CONFIG_DIR;
  if (cli::running_from(RAC_BUILD_BIN_DIR) && std::filesystem::exists(source / "rac.toml")) {
    return source;
  }
  throw ConfigError(
      "no configuration: neither ./config/rac.toml nor the installed etc/rac/rac.toml exists "
      "(use --config-dir)");
}

}  // namespace rac::cell
