#include <gtest/gtest.h>

#include <fstream>

#include "rt/cell/config/rac_config.hpp"
#include "tests/support/temp_dir.hpp"

using rac::cell::ConfigError;
using rac::cell::load_rac_config;

TEST(RacConfig, TheShippedFileLoadsAndMatchesTheDefaults) {
  const auto c = load_rac_config(rac::test::source_dir() / "config" / "rac.toml");
  const rac::cell::RacConfig d;
  EXPECT_EQ(c.sensor.filter, d.sensor.filter);
  EXPECT_DOUBLE_EQ(c.sensor.force_limit_lb, 15.0);
  EXPECT_DOUBLE_EQ(c.alter.period_ms, 28.0);
  EXPECT_EQ(c.alter.baud, 38400);
  EXPECT_EQ(c.threads.alter_cpu, 1);
  EXPECT_DOUBLE_EQ(c.insertion.end_depth_mm, 12.0);
  EXPECT_EQ(c.nnc.profile, "original");
}

TEST(RacConfig, InvalidValuesAreRejectedWithKeyAndReason) {
  rac::test::TempDir d;
  const std::pair<const char*, const char*> cases[] = {
      {"[sensor]\nfilter = 9\n", "sensor.filter: must be 0..6, got 9"},
      {"[sensor]\nfilter = 2.5\n", "sensor.filter: must be a whole number"},
      {"[sensor]\nforce_limit_lb = \"high\"\n", "sensor.force_limit_lb: must be a number"},
      {"[sensor]\nsettle_s = 0.1\n", "sensor.settle_s: must be at least 0.362"},
      {"[sensor]\nsource = \"usb\"\n", "sensor.source: must be"},
      {"[alter]\nbaud = 0\n", "alter.baud: must be 1200..921600"},
      {"[alter]\nperiod = 28\n", "alter.period: unknown key"},
      {"[threads]\nalter_priority = 50\n", "alter_priority: must be above sampler_priority"},
      {"[console]\ntcp_port = 7000\n", "console.token: a TCP console needs a token"},
      {"[gripper]\nforce = 1\n", "gripper: unknown key"},
      {"sensor = 3\n", "sensor: must be a table"},
      {"[sensor\n", ":1:"},
      {"[threads]\nlock_memory = 1\n", "threads.lock_memory: must be true or false"},
  };
  for (const auto& [text, why] : cases) {
    const auto f = d / "rac.toml";
    std::ofstream(f) << text;
    try {
      (void)load_rac_config(f);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(f.string()), std::string::npos) << e.what();
    }
  }
  EXPECT_THROW(load_rac_config(d / "missing.toml"), ConfigError);
}

TEST(RacConfig, AdaptiveSettleMayWaitLessThanTheBudget) {
  rac::test::TempDir d;
  std::ofstream(d / "rac.toml") << "[sensor]\nsettle_s = 0.2\nadaptive_settle = true\n";
  EXPECT_DOUBLE_EQ(load_rac_config(d / "rac.toml").sensor.settle_s, 0.2);
}

#include "rt/cell/config/learning_profile_file.hpp"

TEST(LearningProfileFile, OriginalIsTheBriefVerbatim) {
  const auto p = rac::cell::load_profile(
      rac::cell::profile_path(rac::test::source_dir() / "config", "original"));
  EXPECT_EQ(p.name, "original");
  EXPECT_DOUBLE_EQ(p.learning.network.rho_a, 0.2);
  EXPECT_DOUBLE_EQ(p.learning.network.rho_ab, 0.7);
  EXPECT_DOUBLE_EQ(p.learning.network.rho_b, 0.9);
  EXPECT_DOUBLE_EQ(p.learning.network.beta, 1.0);
  EXPECT_EQ(p.learning.network.epochs, 2);
  EXPECT_DOUBLE_EQ(p.learning.selection.learn_factor, 0.1);
  EXPECT_EQ(p.learning.retrain, rac::nnc::RetrainMode::kFullRebuild);
  EXPECT_FALSE(p.guards.free_space_rule);
  EXPECT_FALSE(p.exploration.enabled);
}

// The original's stop criteria are the thesis's (its operator stopped runs only after 105 and
// 191 motions); rac keeps rac.toml's own cut-off.
TEST(LearningProfileFile, OriginalSetsItsOwnStopCriteriaRacKeepsRacTomls) {
  const auto dir = rac::test::source_dir() / "config";
  const auto config = rac::cell::load_rac_config(dir / "rac.toml");
  const auto original = rac::cell::load_profile(rac::cell::profile_path(dir, "original"));
  const auto rac = rac::cell::load_profile(rac::cell::profile_path(dir, "rac"));
  EXPECT_GE(rac::cell::with_profile(config.insertion, original).oscillation_steps, 105);
  EXPECT_EQ(rac::cell::with_profile(config.insertion, rac).oscillation_steps,
            config.insertion.oscillation_steps);
  EXPECT_EQ(rac::cell::with_profile(config.insertion, rac).free_space_lb,
            config.insertion.free_space_lb);
}

// The product settles adaptively (issue #12: ~11 s a real-clock insertion instead of ~29 s);
// the original keeps the thesis's fixed wait, which its taught knowledge base was read with.
TEST(LearningProfileFile, OriginalKeepsTheFixedSettleRacSettlesAdaptively) {
  const auto dir = rac::test::source_dir() / "config";
  const auto config = rac::cell::load_rac_config(dir / "rac.toml");
  const auto original = rac::cell::load_profile(rac::cell::profile_path(dir, "original"));
  const auto rac = rac::cell::load_profile(rac::cell::profile_path(dir, "rac"));
  EXPECT_TRUE(config.sensor.adaptive_settle);
  EXPECT_FALSE(rac::cell::with_profile(config.sensor, original).adaptive_settle);
  EXPECT_TRUE(rac::cell::with_profile(config.sensor, rac).adaptive_settle);
}

TEST(LearningProfileFile, BadProfilesAreRejected) {
  rac::test::TempDir d;
  const std::pair<const char*, const char*> cases[] = {
      {"[network]\nrho_a = 1.5\n", "network.rho_a: must be 0..1"},
      {"retrain = \"sometimes\"\n", "retrain: must be"},
      {"[guards]\nhope = true\n", "guards.hope: unknown key"},
      {"[network]\nepochs = 0\n", "network.epochs: must be 1..100"},
      {"[insertion]\nadaptive_settle = \"yes\"\n", "insertion.adaptive_settle"},
  };
  for (const auto& [text, why] : cases) {
    std::ofstream(d / "p.toml") << text;
    try {
      (void)rac::cell::load_profile(d / "p.toml");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const rac::cell::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(why), std::string::npos) << e.what();
    }
  }
}
