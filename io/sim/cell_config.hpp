#pragma once
// The simulated cell's physics settings: config/cell/cell.toml (optional; every key optional,
// the defaults below are BRIEF's). Unknown keys, wrong types and bad values are errors naming
// the file and the key.
//   [support] linear_lb_per_mm (15), angular_lbin_per_deg (30: twist about Z, and bending
//             unless bending_lbin_per_deg is given: about the wrist's X/Y), compliance_centre_mm
//             (0: at the tip; the height above it where the linear spring acts)
//   [arm]     errors (true), systematic_leak (false), leak_sign (1), kinematic_leak_axes ("":
//             the commanded axes, e.g. "z" or "x, z", whose leak is linear in the step),
//             backlash_mm (0.05), backlash_deg (0.02),
//             repeatability_mm (0.2: 3 sigma of a PLACE/HOME), stretch (0.6: 0 folded, 1 at
//             full reach, for the sensor's chatter noise)
//   [sensor]  natural_hz (10), damping (0.22), move_kick_lb_per_mm (0.5), impact_min_lb (10),
//             impact_max_lb (18), speed (3), noise_lb (0.005), powered_noise_lb (0.02),
//             stretch_gain (1), drift_lb_per_day (0.5), drift_acceleration (1),
//             load_weight_lb (1.2), load_com_mm (60), quantise (true)
//   [cell]    start_height_mm (8: the tip's height above the top face after PLACE/HOME)
//   [teach]   force_bound_lb (7.5: the level `cellsim teach` presses each DOF to, < the 15 lb
//             force limit), tilt_deg (10: its free-space tilt for Rx / Ry)
#include <filesystem>
#include <string>
#include <string_view>

#include "io/sim/config_error.hpp"
#include "io/sim/contact_model.hpp"
#include "io/sim/puma_motion.hpp"
#include "io/sim/sensor_physics.hpp"

namespace rac::sim {

/// `cellsim teach`'s procedure settings (teach_command.hpp).
struct TeachConfig {
  double force_bound_lb = 7.5;
  double tilt_deg = 10.0;
};

struct CellConfig {
  SupportStiffness support;
  PumaErrorConfig arm;
  double repeatability_mm = 0.2;
  double stretch = 0.6;
  SensorPhysicsConfig sensor;
  double start_height_mm = 8.0;
  TeachConfig teach;
};

/// <config_dir>/cell/cell.toml through the strict reader (rt/core/config/toml_reader.hpp), or
/// the defaults when nothing of that name exists.
/// @throw ConfigError naming the file, the dotted key, what was expected and the value found
///        when it exists but is wrong (not a regular file, syntax, unknown key, bad value).
CellConfig load_cell_config(const std::filesystem::path& config_dir);

}  // namespace rac::sim
