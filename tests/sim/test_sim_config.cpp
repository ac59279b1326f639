// The simulated cell's config files (parts, cell.toml) read through the one strict reader
// (rt/core/config/toml_reader.hpp): each wrong file is refused with the one ConfigError, naming
// the file, the dotted key, what was expected and the value found.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <string>

#include "io/sim/cell_config.hpp"
#include "io/sim/parts.hpp"
#include "rt/cell/config/toml_reader.hpp"
#include "tests/support/temp_dir.hpp"

namespace {

using rac::sim::load_cell_config;
using rac::sim::load_parts_file;

void write(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::FILE* f = std::fopen(file.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fputs(text.c_str(), f);
  std::fclose(f);
}

// The error's text when loading `text` as a parts file, "" when it loads.
std::string parts_error(const rac::test::TempDir& dir, const std::string& text) {
  const auto file = dir / "cell" / "p.toml";
  write(file, text);
  try {
    (void)load_parts_file(file);
  } catch (const rac::config::ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string cell_error(const rac::test::TempDir& dir, const std::string& text) {
  write(dir / "cell" / "cell.toml", text);
  try {
    (void)load_cell_config(dir.path());
  } catch (const rac::config::ConfigError& e) {
    return e.what();
  }
  return "";
}

struct Case {
  const char* text;
  const char* error;  // after "FILE: "
};

TEST(SimConfigFiles, WrongTypesInAPartsFileAreRefusedNamingFileKeyTypeAndValue) {
  rac::test::TempDir dir;
  const std::string file = (dir / "cell" / "p.toml").string();
  const Case cases[] = {
      {"[peg]\nsize_mm = \"25\"\n", "peg.size_mm: must be a number, got string \"25\""},
      {"[peg]\nsection = 5\n", "peg.section: must be a string, got integer 5"},
      {"[hole]\ndepth_mm = true\n", "hole.depth_mm: must be a number, got boolean true"},
      {"[contact]\nfriction = [0.3]\n", "contact.friction: must be a number, got an array"},
      {"peg = 5\n", "peg: must be a table ([peg]), got integer 5"},
      {"[hole]\nclearance_mm = 9.0\n", "hole.clearance_mm: must be 0..5, got 9"},
      {"[hole]\nchamfer = 4\n", "hole.chamfer: unknown key"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(parts_error(dir, c.text), file + ": " + c.error) << c.text;
  }
  EXPECT_EQ(parts_error(dir, "[peg]\nsize_mm = 20\n[hole]\nchamfer_width_mm = 2\n"), "");
}

TEST(SimConfigFiles, WrongTypesInCellTomlAreRefusedNamingFileKeyTypeAndValue) {
  rac::test::TempDir dir;
  const std::string file = (dir / "cell" / "cell.toml").string();
  const Case cases[] = {
      {"[sensor]\nquantise = 1\n", "sensor.quantise: must be true or false, got integer 1"},
      {"[arm]\nerrors = \"no\"\n", "arm.errors: must be true or false, got string \"no\""},
      {"[support]\nlinear_lb_per_mm = \"15\"\n",
       "support.linear_lb_per_mm: must be a number, got string \"15\""},
      {"[teach]\nforce_bound_lb = 20\n", "teach.force_bound_lb: must be 0.5..14.5, got 20"},
      {"[cell]\nheight = 8\n", "cell.height: unknown key"},
      {"sensors = 1\n", "sensors: unknown key"},
      {"[arm]\nkinematic_leak_axes = \"z, w\"\n",
       "arm.kinematic_leak_axes: 'w' in \"z, w\" is not an axis (x, y, z, rx, ry, rz; comma "
       "separated)"},
      {"[arm]\nkinematic_leak_axes = \"z,\"\n",
       "arm.kinematic_leak_axes: '' in \"z,\" is not an axis (x, y, z, rx, ry, rz; comma "
       "separated)"},
  };
  for (const auto& c : cases) {
    EXPECT_EQ(cell_error(dir, c.text), file + ": " + c.error) << c.text;
  }
  EXPECT_EQ(cell_error(dir, "[sensor]\nquantise = false\n"), "");
  EXPECT_EQ(cell_error(dir, "[arm]\nkinematic_leak_axes = \"\"\n"), "");
  write(dir / "cell" / "cell.toml", "[arm]\nkinematic_leak_axes = \" z, rx \"\n");
  const auto axes = load_cell_config(dir.path()).arm.kinematic_leak;
  EXPECT_EQ(axes, (std::array<bool, 6>{false, false, true, true, false, false}));
}

TEST(SimConfigFiles, ADirectoryInPlaceOfAConfigFileIsAnErrorNotAnEmptyConfig) {
  rac::test::TempDir dir;
  std::filesystem::create_directories(dir / "cell" / "cell.toml");
  EXPECT_THROW((void)load_cell_config(dir.path()), rac::sim::ConfigError);
  std::filesystem::create_directories(dir / "cell" / "d.toml");
  EXPECT_THROW((void)load_parts_file(dir / "cell" / "d.toml"), rac::cell::ConfigError);
}

}  // namespace
