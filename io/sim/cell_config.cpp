#include "io/sim/cell_config.hpp"

#include <fstream>
#include <sstream>

namespace rac::sim {
namespace cd = config_detail;

CellConfig parse_cell_config(std::string_view text, const std::string& src) {
  const toml::table root = cd::parse_text(text, src);
  cd::check_keys(root, {"support", "arm", "sensor", "cell", "teach"}, src, "");
  const auto& sup = cd::section(root, "support", src);
  const auto& arm = cd::section(root, "arm", src);
  const auto& sen = cd::section(root, "sensor", src);
  const auto& cell = cd::section(root, "cell", src);
  const auto& teach = cd::section(root, "teach", src);
  cd::check_keys(sup, {"linear_lb_per_mm", "angular_lbin_per_deg", "compliance_centre_mm"}, src,
                 "support");
  cd::check_keys(arm,
                 {"errors", "systematic_leak", "leak_sign", "backlash_mm", "backlash_deg",
                  "repeatability_mm", "stretch"},
                 src, "arm");
  cd::check_keys(sen,
                 {"natural_hz", "damping", "move_kick_lb_per_mm", "impact_min_lb", "impact_max_lb",
                  "speed", "noise_lb", "powered_noise_lb", "stretch_gain", "drift_lb_per_day",
                  "drift_acceleration", "load_weight_lb", "load_com_mm", "quantise"},
                 src, "sensor");
  cd::check_keys(cell, {"start_height_mm"}, src, "cell");
  cd::check_keys(teach, {"force_bound_lb", "tilt_deg"}, src, "teach");

  CellConfig c;
  const auto num = [&](const toml::table& t, std::string_view section, std::string_view key,
                       double& value, double min,
                       double max) { value = cd::number(t, key, value, min, max, src, section); };
  num(sup, "support", "linear_lb_per_mm", c.support.linear_lb_per_mm, 0.1, 1000.0);
  num(sup, "support", "angular_lbin_per_deg", c.support.angular_lbin_per_deg, 0.1, 10000.0);
  num(sup, "support", "compliance_centre_mm", c.support.compliance_centre_mm, 0.0, 500.0);
  c.arm.errors_enabled = cd::flag(arm, "errors", true, src, "arm");
  c.arm.systematic_leak = cd::flag(arm, "systematic_leak", false, src, "arm");
  num(arm, "arm", "leak_sign", c.arm.leak_sign, -1.0, 1.0);
  num(arm, "arm", "backlash_mm", c.arm.backlash_mm, 0.0, 1.0);
  num(arm, "arm", "backlash_deg", c.arm.backlash_deg, 0.0, 1.0);
  num(arm, "arm", "repeatability_mm", c.repeatability_mm, 0.0, 5.0);
  num(arm, "arm", "stretch", c.stretch, 0.0, 1.0);
  auto& s = c.sensor;
  num(sen, "sensor", "natural_hz", s.natural_hz, 1.0, 200.0);
  num(sen, "sensor", "damping", s.damping, 0.01, 0.99);
  num(sen, "sensor", "move_kick_lb_per_mm", s.move_kick_lb_per_mm, 0.0, 100.0);
  num(sen, "sensor", "impact_min_lb", s.impact_min_lb, 0.0, 100.0);
  num(sen, "sensor", "impact_max_lb", s.impact_max_lb, s.impact_min_lb, 100.0);
  num(sen, "sensor", "speed", s.speed, 0.0, 100.0);
  num(sen, "sensor", "noise_lb", s.noise_lb, 0.0, 5.0);
  num(sen, "sensor", "powered_noise_lb", s.powered_noise_lb, 0.0, 5.0);
  num(sen, "sensor", "stretch_gain", s.stretch_gain, 0.0, 10.0);
  num(sen, "sensor", "drift_lb_per_day", s.drift_lb_per_day, 0.0, 100.0);
  num(sen, "sensor", "drift_acceleration", s.drift_acceleration, 0.0, 1e7);
  num(sen, "sensor", "load_weight_lb", s.load_weight_lb, 0.0, 50.0);
  num(sen, "sensor", "load_com_mm", s.load_com_mm, -500.0, 500.0);
  s.quantise = cd::flag(sen, "quantise", true, src, "sensor");
  num(cell, "cell", "start_height_mm", c.start_height_mm, 0.5, 200.0);
  // Below the 15 lb force limit: a taught press must not trip it.
  num(teach, "teach", "force_bound_lb", c.teach.force_bound_lb, 0.5, 14.5);
  num(teach, "teach", "tilt_deg", c.teach.tilt_deg, 0.5, 45.0);
  return c;
}

CellConfig load_cell_config(const std::filesystem::path& config_dir) {
  const auto path = config_dir / "cell" / "cell.toml";
  if (!std::filesystem::exists(path)) return {};
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string() + ": cannot open");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_cell_config(text.str(), path.string());
}

}  // namespace rac::sim
