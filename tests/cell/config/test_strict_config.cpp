// Issue 14 items 7, 9 and 15: every config file goes through the one strict reader. A wrong
// type names the file, the key, what was expected and the value found; a path that is not a
// regular readable file is an error; values that would make the cell useless are refused at
// load, naming the key.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <fstream>
#include <string>

#include "rt/cell/campaign/campaign_plan.hpp"
#include "rt/cell/config/rac_config.hpp"
#include "tests/support/temp_dir.hpp"

namespace rac::cell {
namespace {

constexpr const char* kGoodCampaign =
    "parts = \"circular-chamfered\"\nkb = \"kb/pkb_chamfered.csv\"\n";
constexpr const char* kOneInsertion = "\n[[insertion]]\noffset = [-0.8, -0.4, 0.0]\n";

std::string campaign_error(const rac::test::TempDir& dir, const std::string& head,
                           const std::string& insertion = kOneInsertion) {
  const auto file = dir / "c.toml";
  std::ofstream(file, std::ios::trunc) << head << insertion;
  try {
    (void)load_campaign(file);
  } catch (const CampaignError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(StrictConfig, WrongTypesInACampaignNameKeyExpectedTypeAndValue) {
  rac::test::TempDir dir;
  const std::string g = kGoodCampaign;
  EXPECT_EQ(campaign_error(dir, g + "seed = \"one\"\n"),
            (dir / "c.toml").string() + ": seed: must be a whole number, got string \"one\"");
  EXPECT_NE(
      campaign_error(dir, g + "seed = 2.5\n").find("seed: must be a whole number, got float 2.5"),
      std::string::npos);
  EXPECT_NE(
      campaign_error(dir, g + "profile = 5\n").find("profile: must be a string, got integer 5"),
      std::string::npos);
  EXPECT_NE(campaign_error(dir, g + "name = 5\n").find("name: must be a string, got integer 5"),
            std::string::npos);
  EXPECT_NE(campaign_error(dir, "parts = \"circular-chamfered\"\nkb = 5\n")
                .find("kb: must be a string, got integer 5"),
            std::string::npos);
  const std::string offset = "\n[[insertion]]\noffset = [-0.8, -0.4, 0.0]\n";
  EXPECT_NE(campaign_error(dir, g, offset + "repeat = \"9\"\n")
                .find("insertion[1].repeat: must be a whole number, got string \"9\""),
            std::string::npos);
  EXPECT_NE(campaign_error(dir, g, offset + "repeat = 2.5\n")
                .find("insertion[1].repeat: must be a whole number, got float 2.5"),
            std::string::npos);
  EXPECT_NE(campaign_error(dir, g, offset + "parts = 5\n")
                .find("insertion[1].parts: must be a string, got integer 5"),
            std::string::npos);
  EXPECT_EQ(campaign_error(dir, g), "accepted");
}

TEST(StrictConfig, ADirectoryOrFifoInPlaceOfAConfigIsAnError) {
  rac::test::TempDir dir;
  std::filesystem::create_directory(dir / "rac.toml");
  try {
    (void)load_rac_config(dir / "rac.toml");
    FAIL() << "a directory was read as a config";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("not a regular file (a directory)"), std::string::npos)
        << e.what();
  }
  ASSERT_EQ(::mkfifo((dir / "fifo.toml").c_str(), 0600), 0);
  EXPECT_THROW((void)load_rac_config(dir / "fifo.toml"), ConfigError);  // and does not hang
  std::filesystem::create_directory(dir / "c.toml");
  EXPECT_THROW((void)load_campaign(dir / "c.toml"), CampaignError);
}

std::string rac_config_error(const rac::test::TempDir& dir, const std::string& toml) {
  const auto file = dir / "rac.toml";
  std::ofstream(file, std::ios::trunc) << toml;
  try {
    (void)load_rac_config(file);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(StrictConfig, ValuesThatMakeTheCellUselessAreRefusedAtLoadNamingTheKey) {
  rac::test::TempDir dir;
  EXPECT_NE(
      rac_config_error(dir, "[alter]\nmax_linear_mm = 0\n").find("alter.max_linear_mm: must be"),
      std::string::npos);
  EXPECT_NE(rac_config_error(dir, "[alter]\nmax_angular_deg = 0\n").find("alter.max_angular_deg"),
            std::string::npos);
  EXPECT_NE(rac_config_error(dir, "[nnc]\nekb_file = \"../../../../../../\"\n")
                .find("nnc.ekb_file: must be a plain file name"),
            std::string::npos);
  EXPECT_NE(rac_config_error(dir, "[nnc]\nekb_file = \"/etc/passwd\"\n").find("nnc.ekb_file"),
            std::string::npos);
  EXPECT_NE(rac_config_error(dir, "[envelope]\nlateral_mm = 0\n").find("envelope.lateral_mm"),
            std::string::npos);
  EXPECT_NE(rac_config_error(dir, "[sensor]\nfilter = \"3\"\n")
                .find("sensor.filter: must be a whole number, got string \"3\""),
            std::string::npos);
  EXPECT_NE(rac_config_error(dir, "[alter]\nsimulator_wire = \"tcp\"\n")
                .find("alter.simulator_wire: must be \"socket\" or \"pty\""),
            std::string::npos);
  EXPECT_EQ(rac_config_error(dir, "[alter]\nsimulator_wire = \"pty\"\n"), "accepted");
  EXPECT_EQ(rac_config_error(dir, "[nnc]\nekb_file = \"mine.kb\"\n"), "accepted");
}

}  // namespace
}  // namespace rac::cell
