// The simulated cell as VAL's arm: belief versus truth, contact after ALTER increments, the
// sensor samples, and the supervisor scenario commands.
#include <gtest/gtest.h>

#include <cmath>

#include "io/sim/simulated_cell.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/temp_dir.hpp"

namespace rac::sim {
namespace {

const val::AlterMode kWorldCumulative{val::AlterFrame::kWorld, val::Accumulation::kCumulative};

std::filesystem::path config_dir() { return rac::test::source_dir() / "config"; }

// Mean of `n` samples (lb, lb·in) after letting `settle` samples pass.
Wrench6 settled(SimulatedCell& cell, int settle = 4000, int n = 256) {
  Wrench6 sum = Wrench6::Zero();
  for (int i = 0; i < settle + n; ++i) {
    const Wrench6 s = cell.sample();
    if (i >= settle) sum += s;
  }
  return sum / n;
}

TEST(SimulatedCell, VALReportsTheCommandedPathWhileTheTruthCarriesTheArmsErrors) {
  SimulatedCell cell(config_dir(), "circular-chamfered", CellConfig{}, 5);
  cell.place(0.0, 0.0, 0.0);
  cell.begin_alter(kWorldCumulative);
  for (int i = 0; i < 20; ++i) cell.apply(val::Increment{0, 0, -0.4, 0, 0, 0}, kWorldCumulative);
  EXPECT_NEAR(cell.pose().z, 8.0 - 8.0, 1e-9);  // VAL's belief: exactly 20 x 0.4 mm
  EXPECT_EQ(cell.pose().x, 0.0);
  // Truth: Z steps average 0.415 mm (+-0.055 each), with up to 16% leaking into X.
  const double travelled = 8.0 - cell.truth().z_mm;
  EXPECT_NEAR(travelled, 20 * 0.415, 3 * 0.055 * std::sqrt(20.0));
  EXPECT_NE(cell.truth().x_mm, 0.0);
  EXPECT_LT(std::abs(cell.truth().x_mm), 20 * 0.415 * 0.16 + 0.2);
  EXPECT_EQ(cell.contact().actual.z_mm, cell.truth().z_mm);  // still in free space
}

TEST(SimulatedCell, PressingOnTheFaceShowsInTheSettledSensorSamples) {
  CellConfig config;
  config.sensor.noise_lb = 0.0;
  config.sensor.powered_noise_lb = 0.0;
  config.repeatability_mm = 0.0;
  SimulatedCell cell(config_dir(), "square-chamfered", config, 2);
  cell.place(30.0, 20.0, 0.0);
  const Wrench6 free = settled(cell);
  EXPECT_NEAR(free[2], -config.sensor.load_weight_lb, 0.01);  // only the load's weight
  cell.begin_alter(kWorldCumulative);
  for (int i = 0; i < 22; ++i) cell.apply(val::Increment{0, 0, -0.4, 0, 0, 0}, kWorldCumulative);
  ASSERT_EQ(cell.contact().state, ContactState::kFace);
  const Wrench6 pressed = settled(cell);
  EXPECT_NEAR(pressed[2] - free[2], cell.contact().wrench.fz(), 0.02 * cell.contact().wrench.fz());
  EXPECT_GT(cell.contact().wrench.fz(), 5.0);
}

TEST(SimulatedCell, SamplesAndIncrementsAllocateNothing) {
  SimulatedCell cell(config_dir(), "circular-chamfered", CellConfig{}, 1);
  cell.begin_alter(kWorldCumulative);
  rac::test::AllocationScope scope;
  for (int i = 0; i < 30; ++i) {
    cell.apply(val::Increment{0.01, 0, -0.4, 0, 0, 0}, kWorldCumulative);
    for (int k = 0; k < 224; ++k) (void)cell.sample();
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_EQ(cell.dropped_events(), 0u);
}

TEST(SimulatedCell, ScenarioCommandsAnswerLikeVAL) {
  SimulatedCell cell(config_dir(), "circular-chamfered", CellConfig{}, 1);
  auto r = cell.command("PLACE", "1.5 -0.5 2", false);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->front(), "Placed at 1.500 -0.500 2.000");
  EXPECT_NEAR(cell.truth().x_mm, 1.5, 0.2);
  EXPECT_EQ(cell.truth().rz_deg, 2.0);
  EXPECT_EQ(cell.pose().x, 0.0);  // VAL does not know the offset
  EXPECT_EQ(cell.pose().z, 8.0);
  r = cell.command("PLACE", "1.5 x 2", false);
  EXPECT_EQ(r->front().rfind("*Invalid argument*", 0), 0u);
  r = cell.command("PLACE", "1 2 3", true);
  EXPECT_EQ(r->front(), "*Program already executing*");
  r = cell.command("PARTS", "no-such-parts", false);
  EXPECT_EQ(r->front().rfind("*Invalid argument*", 0), 0u);
  r = cell.command("PARTS", "square-chamferless", false);
  EXPECT_EQ(r->front(), "Parts square-chamferless");
  EXPECT_EQ(cell.parts().section, SectionKind::kSquare);
  r = cell.command("TRUTH", "", false);
  EXPECT_NE(r->front().find("state=free"), std::string::npos);
  EXPECT_FALSE(cell.command("SPEED", "3", false));  // VAL's own command: falls through
}

}  // namespace
}  // namespace rac::sim
