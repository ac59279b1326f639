#include "io/sim/cell_config.hpp"

#include <algorithm>
#include <array>
#include <string>
#include <string_view>

namespace rac::sim {
namespace {

void read_support(config::TomlReader r, SupportStiffness& s) {
  r.number("linear_lb_per_mm", s.linear_lb_per_mm, 0.1, 1000.0);
  r.number("angular_lbin_per_deg", s.angular_lbin_per_deg, 0.1, 10000.0);
  r.number("bending_lbin_per_deg", s.bending_lbin_per_deg, 0.1, 10000.0);
  r.number("compliance_centre_mm", s.compliance_centre_mm, 0.0, 500.0);
  r.reject_unknown_keys();
}

// "z" or "x, z" or "" (none): the axes whose leak is linear in the step.
std::array<bool, 6> parse_leak_axes(const config::TomlReader& r, const std::string& text) {
  static constexpr std::array<std::string_view, 6> kNames{"x", "y", "z", "rx", "ry", "rz"};
  std::array<bool, 6> axes{};
  if (text.find_first_not_of(' ') == std::string::npos) return axes;  // none
  for (std::size_t start = 0; start <= text.size();) {
    const std::size_t comma = std::min(text.find(',', start), text.size());
    std::string name = text.substr(start, comma - start);
    std::erase(name, ' ');
    start = comma + 1;
    const auto* it = std::find(kNames.begin(), kNames.end(), name);
    if (it == kNames.end()) {
      std::string why = r.file().string();
      why.append(": ").append(r.prefix()).append("kinematic_leak_axes: '").append(name);
      why.append("' in \"").append(text).append(
          "\" is not an axis (x, y, z, rx, ry, rz; comma separated)");
      throw config::ConfigError(why);
    }
    axes[static_cast<std::size_t>(it - kNames.begin())] = true;
  }
  return axes;
}

void read_arm(config::TomlReader r, CellConfig& c) {
  r.boolean("errors", c.arm.errors_enabled);
  r.boolean("systematic_leak", c.arm.systematic_leak);
  r.number("leak_sign", c.arm.leak_sign, -1.0, 1.0);
  std::string kinematic;
  r.text("kinematic_leak_axes", kinematic);
  c.arm.kinematic_leak = parse_leak_axes(r, kinematic);
  r.number("backlash_mm", c.arm.backlash_mm, 0.0, 1.0);
  r.number("backlash_deg", c.arm.backlash_deg, 0.0, 1.0);
  r.number("repeatability_mm", c.repeatability_mm, 0.0, 5.0);
  r.number("stretch", c.stretch, 0.0, 1.0);
  r.reject_unknown_keys();
}

void read_sensor(config::TomlReader r, SensorPhysicsConfig& s) {
  r.number("natural_hz", s.natural_hz, 1.0, 200.0);
  r.number("damping", s.damping, 0.01, 0.99);
  r.number("move_kick_lb_per_mm", s.move_kick_lb_per_mm, 0.0, 100.0);
  r.number("impact_min_lb", s.impact_min_lb, 0.0, 100.0);
  r.number("impact_max_lb", s.impact_max_lb, s.impact_min_lb, 100.0);
  r.number("speed", s.speed, 0.0, 100.0);
  r.number("noise_lb", s.noise_lb, 0.0, 5.0);
  r.number("powered_noise_lb", s.powered_noise_lb, 0.0, 5.0);
  r.number("stretch_gain", s.stretch_gain, 0.0, 10.0);
  r.number("drift_lb_per_day", s.drift_lb_per_day, 0.0, 100.0);
  r.number("drift_acceleration", s.drift_acceleration, 0.0, 1e7);
  r.number("load_weight_lb", s.load_weight_lb, 0.0, 50.0);
  r.number("load_com_mm", s.load_com_mm, -500.0, 500.0);
  r.boolean("quantise", s.quantise);
  r.reject_unknown_keys();
}

}  // namespace

CellConfig load_cell_config(const std::filesystem::path& config_dir) {
  const auto path = config_dir / "cell" / "cell.toml";
  std::error_code ec;
  if (!std::filesystem::exists(std::filesystem::symlink_status(path, ec))) return {};
  const toml::table root = config::parse_toml_file(path);
  config::TomlReader file(path, root);
  CellConfig c;
  read_support(file.table("support"), c.support);
  read_arm(file.table("arm"), c);
  read_sensor(file.table("sensor"), c.sensor);
  config::TomlReader cell = file.table("cell");
  cell.number("start_height_mm", c.start_height_mm, 0.5, 200.0);
  cell.reject_unknown_keys();
  config::TomlReader teach = file.table("teach");
  // Below the 15 lb force limit: a taught press must not trip it.
  teach.number("force_bound_lb", c.teach.force_bound_lb, 0.5, 14.5);
  teach.number("tilt_deg", c.teach.tilt_deg, 0.5, 90.0);
  teach.reject_unknown_keys();
  file.reject_unknown_keys();
  return c;
}

}  // namespace rac::sim
