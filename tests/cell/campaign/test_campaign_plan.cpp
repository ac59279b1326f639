#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "rt/cell/campaign/campaign_plan.hpp"
#include "tests/support/temp_dir.hpp"

using rac::cell::CampaignError;
using rac::cell::load_campaign;

namespace {
std::filesystem::path write(const rac::test::TempDir& d, const std::string& text) {
  const auto p = d / "c.toml";
  std::ofstream(p) << text;
  return p;
}
}  // namespace

TEST(CampaignPlan, ExpandsRepeatsInOrder) {
  rac::test::TempDir d;
  const auto plan = load_campaign(write(d, R"(
parts = "circular-chamfered"
kb = "kb/pkb-chamfered.kb"
[[insertion]]
offset = [-0.8, -0.4, 0.0]
repeat = 9
[[insertion]]
offset = [-2.5, -2.5, 0]
learning = "OFF"
repeat = 2
parts = "square-chamfered"
)"));
  EXPECT_EQ(plan.name, "c");
  EXPECT_EQ(plan.profile, "original");
  ASSERT_EQ(plan.insertions.size(), 11u);
  EXPECT_EQ(plan.insertions[0].learning, rac::nnc::LearningState::kOn);
  EXPECT_DOUBLE_EQ(plan.insertions[8].offset[0], -0.8);
  EXPECT_EQ(plan.insertions[9].learning, rac::nnc::LearningState::kOff);
  EXPECT_EQ(plan.insertions[10].parts, "square-chamfered");
}

TEST(CampaignPlan, RandomOffsetsAreSeededAndInsideTheEnvelope) {
  rac::test::TempDir d;
  const std::string text = R"(
parts = "circular-chamfered"
kb = "kb/pkb-chamfered.kb"
seed = 7
[random]
count = 50
[[random.envelope]]
name = "original"
xy_mm = 1.5
rz_deg = 3.0
[[random.envelope]]
name = "beyond"
xy_mm = 5.0
rz_deg = 8.0
)";
  const auto a = load_campaign(write(d, text));
  const auto b = load_campaign(write(d, text));
  ASSERT_EQ(a.insertions.size(), 100u);
  for (std::size_t i = 0; i < 100; ++i) {
    EXPECT_EQ(a.insertions[i].offset, b.insertions[i].offset);
    const double lim = i < 50 ? 1.5 : 5.0;
    EXPECT_LE(std::fabs(a.insertions[i].offset[0]), lim);
    EXPECT_EQ(a.insertions[i].envelope, i < 50 ? "original" : "beyond");
  }
}

TEST(CampaignPlan, BadFilesNameTheKeyAndReason) {
  rac::test::TempDir d;
  const std::pair<const char*, const char*> cases[] = {
      {"kb='k'\n[[insertion]]\noffset=[0,0,0]\n", "parts: missing"},
      {"parts='p'\nkb='k'\n[[insertion]]\noffset=[0,0]\n", "insertion[1].offset: must be"},
      {"parts='p'\nkb='k'\n[[insertion]]\noffset=[0,0,0]\nlearning='MAYBE'\n", "learning: must be one of"},
      {"parts='p'\nkb='k'\n[[insertion]]\noffset=[0,0,0]\nrepeat=0\n", "repeat: must be 1..10000"},
      {"parts='p'\nkb='k'\nspeed=3\n[[insertion]]\noffset=[0,0,0]\n", "speed: unknown key"},
      {"parts='p'\nkb='k'\n", "either [[insertion]]"},
      {"parts='p'\nkb='k'\n[[insertion]]\noffset=[0,0,'x']\n", "element 3 is not a number"},
      {"parts='p'\nkb=\n", ":2:"},
  };
  for (const auto& [text, why] : cases) {
    try {
      (void)load_campaign(write(d, text));
      ADD_FAILURE() << text << " was accepted";
    } catch (const CampaignError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  }
}

TEST(CampaignPlan, EveryShippedCampaignLoads) {
  const auto dir = rac::test::source_dir() / "config" / "campaigns";
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.path().extension() != ".toml") continue;
    const auto plan = load_campaign(e.path());
    EXPECT_FALSE(plan.insertions.empty()) << e.path();
    ++n;
  }
  EXPECT_EQ(n, 8);
  EXPECT_EQ(load_campaign(dir / "circular-chamfered.toml").insertions.size(), 16u);
  EXPECT_EQ(load_campaign(dir / "rotational.toml").insertions.size(), 25u);
  EXPECT_EQ(load_campaign(dir / "random.toml").insertions.size(), 400u);
}

// One learning-state parser (nnc's) for campaign files, the console and reports: case does not
// matter, and an unknown state is refused with the text it was given.
TEST(CampaignPlan, LearningStatesAreReadByTheOneParser) {
  rac::test::TempDir d;
  const auto plan = load_campaign(write(d,
                                        "parts='p'\nkb='k'\n[[insertion]]\noffset=[0,0,0]\n"
                                        "learning='stop'\n"));
  ASSERT_EQ(plan.insertions.size(), 1u);
  EXPECT_EQ(plan.insertions[0].learning, rac::nnc::LearningState::kStop);
  try {
    (void)load_campaign(write(d,
                              "parts='p'\nkb='k'\n[random]\nlearning='PAUSE'\n"
                              "[[random.envelope]]\nname='e'\nxy_mm=1\nrz_deg=1\n"));
    ADD_FAILURE() << "PAUSE was accepted";
  } catch (const CampaignError& e) {
    EXPECT_NE(std::string(e.what()).find(
                  "random.learning: must be one of ON, OFF, START, STOP (not \"PAUSE\")"),
              std::string::npos)
        << e.what();
  }
}
