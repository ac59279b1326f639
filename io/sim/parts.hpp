#pragma once
// The parts of one insertion task: a peg and the block with its hole, read from
// config/cell/<NAME>.toml (one file per cross-section and chamfer choice, BRIEF's defaults).
//
// Geometry (world frame, the contact model's frame): origin at the centre of the hole's top
// face, Z up, the hole's axis along Z. The block's top face is z = 0, it spans
// |x|, |y| <= block_size/2. The hole has the hole section (peg section grown by half the
// diametral clearance) from z = -chamfer_width down to z = -depth, and a 45° chamfer above it:
// at height z in [-w, 0] the opening is the hole section grown by (w + z), so the chamfer is
// w wide measured horizontally and w deep. Chamferless parts have w = 0.
//
// File format (every key optional, BRIEF's default when absent; unknown keys, wrong types and
// values out of range are errors naming the file and the key, e.g.
// "cell/x.toml: peg.size_mm: must be a number, got string \"25\""):
//   [peg]     section = "circular" | "square" | "radiused-square"
//             size_mm (diameter or side, 25), length_mm (15), corner_radius_mm (12.5)
//   [hole]    clearance_mm (diametral, 0.1), chamfer_width_mm (4; 0 = chamferless),
//             depth_mm (20), block_size_mm (100)
//   [contact] friction (Coulomb coefficient, 0.3 for aluminium on aluminium)
#include <filesystem>
#include <string>
#include <string_view>

#include "io/sim/config_error.hpp"
#include "io/sim/section.hpp"

namespace rac::sim {

struct PartsConfig {
  std::string name;  ///< the file's stem, e.g. "circular-chamfered"
  SectionKind section = SectionKind::kCircular;
  double peg_size_mm = 25.0;       ///< diameter (circular) or side (square shapes)
  double peg_length_mm = 15.0;     ///< body length above the tip
  double corner_radius_mm = 12.5;  ///< rounded corner (radiused-square only)
  double clearance_mm = 0.1;       ///< diametral: hole size = peg size + clearance
  double chamfer_width_mm = 4.0;   ///< 45° chamfer, measured horizontally; 0 = none
  double hole_depth_mm = 20.0;
  double block_size_mm = 100.0;
  double friction = 0.3;  ///< Coulomb coefficient, static = kinetic

  [[nodiscard]] Section peg_section() const noexcept;
  [[nodiscard]] Section hole_section() const noexcept;
  [[nodiscard]] bool chamfered() const noexcept { return chamfer_width_mm > 0.0; }
};

/// Reads `path` through the strict reader (rt/core/config/toml_reader.hpp).
/// @throw ConfigError naming the file and, for a bad value, the dotted key, what was expected
///        and the value found (missing or not a regular file, syntax, unknown key, bad value)
PartsConfig load_parts_file(const std::filesystem::path& path);

/// The configuration directory: `requested` when given, else ./config when it holds cell/,
/// else the source tree's config/. @throw ConfigError when none exists.
std::filesystem::path find_config_dir(const std::filesystem::path& requested);

/// Loads <config_dir>/cell/<name>.toml. `name` is a bare name ([a-z0-9-]+).
/// @throw ConfigError (bad name, missing file, bad content)
PartsConfig load_parts(const std::filesystem::path& config_dir, const std::string& name);

}  // namespace rac::sim
