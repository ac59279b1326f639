#include "io/sim/parts.hpp"

#include <fstream>
#include <sstream>

#include "cli/install_paths.hpp"

namespace rac::sim {
namespace cd = config_detail;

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

SectionKind parse_section(const std::string& value, const std::string& source) {
  if (value == "circular") return SectionKind::kCircular;
  if (value == "square") return SectionKind::kSquare;
  if (value == "radiused-square") return SectionKind::kRadiusedSquare;
  throw ConfigError(source + ": [peg] section = \"" + value +
                    "\": expected \"circular\", \"square\" or \"radiused-square\"");
}

void check_consistency(const PartsConfig& p, const std::string& source) {
  if (p.section == SectionKind::kRadiusedSquare && p.corner_radius_mm > 0.5 * p.peg_size_mm) {
    throw ConfigError(source + ": [peg] corner_radius_mm exceeds half the peg's side");
  }
  const double opening = p.peg_size_mm + p.clearance_mm + 2.0 * p.chamfer_width_mm;
  if (opening * (p.section == SectionKind::kCircular ? 1.0 : 1.4142) >= p.block_size_mm) {
    throw ConfigError(source + ": [hole] block_size_mm too small for the hole and its chamfer");
  }
  if (p.chamfer_width_mm >= p.hole_depth_mm) {
    throw ConfigError(source + ": [hole] chamfer_width_mm must be less than depth_mm");
  }
}

}  // namespace

PartsConfig parse_parts(std::string_view text, const std::string& source, const std::string& name) {
  const toml::table root = cd::parse_text(text, source);
  cd::check_keys(root, {"peg", "hole", "contact"}, source, "");
  const auto& peg = cd::section(root, "peg", source);
  const auto& hole = cd::section(root, "hole", source);
  const auto& contact = cd::section(root, "contact", source);
  cd::check_keys(peg, {"section", "size_mm", "length_mm", "corner_radius_mm"}, source, "peg");
  cd::check_keys(hole, {"clearance_mm", "chamfer_width_mm", "depth_mm", "block_size_mm"}, source,
                 "hole");
  cd::check_keys(contact, {"friction"}, source, "contact");

  PartsConfig p;
  p.name = name;
  p.section = parse_section(cd::text(peg, "section", "circular", source, "peg"), source);
  p.peg_size_mm = cd::number(peg, "size_mm", p.peg_size_mm, 1.0, 200.0, source, "peg");
  p.peg_length_mm = cd::number(peg, "length_mm", p.peg_length_mm, 1.0, 500.0, source, "peg");
  p.corner_radius_mm =
      cd::number(peg, "corner_radius_mm", p.corner_radius_mm, 0.1, 100.0, source, "peg");
  p.clearance_mm = cd::number(hole, "clearance_mm", p.clearance_mm, 0.0, 5.0, source, "hole");
  p.chamfer_width_mm =
      cd::number(hole, "chamfer_width_mm", p.chamfer_width_mm, 0.0, 50.0, source, "hole");
  p.hole_depth_mm = cd::number(hole, "depth_mm", p.hole_depth_mm, 1.0, 500.0, source, "hole");
  p.block_size_mm =
      cd::number(hole, "block_size_mm", p.block_size_mm, 10.0, 2000.0, source, "hole");
  p.friction = cd::number(contact, "friction", p.friction, 0.0, 5.0, source, "contact");
  check_consistency(p, source);
  return p;
}

PartsConfig load_parts_file(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path.string() + ": cannot open parts file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_parts(text.str(), path.string(), path.stem().string());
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
  const auto path = config_dir / "cell" / (name + ".toml");
  if (!std::filesystem::exists(path)) {
    throw ConfigError("parts \"" + name + "\": no file " + path.string());
  }
  return load_parts_file(path);
}

}  // namespace rac::sim
