// The oscillation detector: a limit cycle is stopped, a slow search is not.
#include <gtest/gtest.h>

#include <vector>

#include "rt/cell/insertion/oscillation_detector.hpp"

namespace rac::cell {
namespace {

using nnc::Motion;

// Feeds the motions in a loop at a constant depth; true once the detector fires.
bool fires(const std::vector<Motion>& cycle, int steps, double depth_per_step = 0) {
  OscillationDetector d(16);
  double depth = 0;
  for (int i = 0; i < steps; ++i) {
    depth += depth_per_step;
    if (d.record(cycle[static_cast<std::size_t>(i) % cycle.size()], depth)) return true;
  }
  return false;
}

TEST(OscillationDetector, AZPlusZMinusCycleOnAFlatFaceIsAnOscillation) {
  EXPECT_TRUE(fires({Motion::kZPlus, Motion::kZMinus}, 40));
}

TEST(OscillationDetector, XPlusXMinusDitheringIsAnOscillation) {
  EXPECT_TRUE(fires({Motion::kXPlus, Motion::kXMinus, Motion::kZMinus}, 40));
}

TEST(OscillationDetector, AligningARotationWithLiftsBetweenIsProgress) {
  // Rz steps of 0.22 deg with a lift and a descent between them: no depth gained for dozens
  // of steps, many Z+/Z- reversals, yet the peg turns steadily toward the hole.
  EXPECT_FALSE(fires({Motion::kRzPlus, Motion::kZPlus, Motion::kZMinus}, 120));
}

TEST(OscillationDetector, MovingAcrossAChamferWithLiftsIsProgress) {
  EXPECT_FALSE(fires({Motion::kXPlus, Motion::kZPlus, Motion::kZMinus, Motion::kYPlus}, 120));
}

TEST(OscillationDetector, DescendingIsNeverAnOscillation) {
  EXPECT_FALSE(fires({Motion::kZPlus, Motion::kZMinus}, 40, 0.1));
}

TEST(OscillationDetector, ItNeedsAFullWindowBeforeItJudges) {
  EXPECT_FALSE(fires({Motion::kZPlus, Motion::kZMinus}, 15));
}

}  // namespace
}  // namespace rac::cell
