#include "io/sim/parts.hpp"

#include "cli/install_paths.hpp"

namespace rac::sim {
Section PartsConfig::peg_section() const noexcept {
  return Section(section, 0.5 * peg_size_mm, corner_radius_mm);
}

Section PartsConfig::hole_section() const noexcept {
  // Growing the whole outline by half the diametral clearance keeps the rounded corner's
  // centre, so the radiused hole's corner radius is rho + clearance/2.
  const double grow = 0.5 * clearance_mm;
  return Section(section, 0.5 * peg_size_mm + grow, corner_radius_mm + grow);
}

namespace {

SectionKind parse_section(config::TomlReader& peg) {
  std::string value = "circular";
  peg.text("section", value);
  if (value == "circular") return SectionKind::kCircular;
  if (value == "square") return SectionKind::kSquare;
  if (value == "radiused-square") return SectionKind::kRadiusedSquare;
  peg.fail("section",
           "must be \"circular\", \"square\" or \"radiused-square\", got \"" + value + "\"");
}

void check_consistency(const PartsConfig& p, const config::TomlReader& peg,
                       const config::TomlReader& hole) {
  if (p.section == SectionKind::kRadiusedSquare && p.corner_radius_mm > 0.5 * p.peg_size_mm) {
    peg.fail("corner_radius_mm", "exceeds half the peg's side");
  }
  const double opening = p.peg_size_mm + p.clearance_mm + 2.0 * p.chamfer_width_mm;
  if (opening * (p.section == SectionKind::kCircular ? 1.0 : 1.4142) >= p.block_size_mm) {
    hole.fail("block_size_mm", "too small for the hole and its chamfer");
  }
  if (p.chamfer_width_mm >= p.hole_depth_mm) {
    hole.fail("chamfer_width_mm", "must be less than depth_mm");
  }
}

}  // namespace

PartsConfig load_parts_file(const std::filesystem::path& path) {
  const toml::table root = config::parse_toml_file(path);
  config::TomlReader file(path, root);
  config::TomlReader peg = file.table("peg");
  config::TomlReader hole = file.table("hole");
  config::TomlReader contact = file.table("contact");
  PartsConfig p;
  p.name = path.stem().string();
  p.section = parse_section(peg);
  peg.number("size_mm", p.peg_size_mm, 1.0, 200.0);
  peg.number("length_mm", p.peg_length_mm, 1.0, 500.0);
  peg.number("corner_radius_mm", p.corner_radius_mm, 0.1, 100.0);
  hole.number("clearance_mm", p.clearance_mm, 0.0, 5.0);
  hole.number("chamfer_width_mm", p.chamfer_width_mm, 0.0, 50.0);
  hole.number("depth_mm", p.hole_depth_mm, 1.0, 500.0);
  hole.number("block_size_mm", p.block_size_mm, 10.0, 2000.0);
  contact.number("friction", p.friction, 0.0, 5.0);
  for (const config::TomlReader* r : {&file, &peg, &hole, &contact}) r->reject_unknown_keys();
  check_consistency(p, peg, hole);
  return p;
}

std::filesystem::path find_config_dir(const std::filesystem::path& requested) {
  namespace fs = std::filesystem;
  if (!requested.empty()) {
    if (!fs::is_directory(requested)) {
      throw ConfigError("--config-dir " + requested.string() + ": not a directory");
    }
    return requested;
  }
  if (fs::is_directory("config/cell")) return "config";
  if (auto installed = cli::installed_config_dir("cell")) return *installed;
#ifdef RAC_SOURCE_CONFIG_DIR
  if (cli::running_from(RAC_BUILD_BIN_DIR) &&
      fs::is_directory(fs::path(RAC_SOURCE_CONFIG_DIR) / "cell")) {
    return RAC_SOURCE_CONFIG_DIR;
  }
#endif
  throw ConfigError(
      "no configuration directory: neither ./config/cell nor the installed etc/rac/cell");
}

PartsConfig load_parts(const std::filesystem::path& config_dir, const std::string& name) {
  const bool bare =
      !name.empty() &&
      name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789-") == std::string::npos;
  if (!bare) throw ConfigError("parts name \"" + name + "\": expected [a-z0-9-]+");
  return load_parts_file(config_dir / "cell" / (name + ".toml"));
}

}  // namespace rac::sim
