// The PUMA's motion errors against BRIEF's measured table.
#include <gtest/gtest.h>

#include <cmath>

#include "io/sim/puma_motion.hpp"
#include "tests/support/alloc_counter.hpp"

namespace rac::sim {
namespace {

constexpr const char* kAxis[6] = {"X", "Y", "Z", "Rx", "Ry", "Rz"};

TEST(PumaMotion, MeanStepAndSpreadOverAThousandStepsMatchTheTable) {
  const PumaErrorConfig config;
  for (int k = 0; k < 6; ++k) {
    PumaMotion arm(config, 42 + k);
    PumaMotion::Vector6 step{};
    step[k] = k < 3 ? config.nominal_linear_step_mm : config.nominal_angular_step_deg;
    double sum = 0, sum2 = 0, leak_max = 0, leak_sum = 0, leak_abs = 0;
    constexpr int kSteps = 1000;
    for (int i = 0; i < kSteps; ++i) {
      const auto moved = arm.execute(step);  // same direction: no backlash
      sum += moved[k];
      sum2 += moved[k] * moved[k];
      const double leak = moved[config.axes[k].leak_axis] / moved[k];
      leak_max = std::max(leak_max, std::abs(leak));
      leak_sum += leak;
      leak_abs += std::abs(leak);
    }
    const double mean = sum / kSteps;
    const double sd = std::sqrt(sum2 / kSteps - mean * mean);
    EXPECT_NEAR(mean, config.axes[k].mean_step, 0.1 * config.axes[k].mean_step) << kAxis[k];
    EXPECT_NEAR(sd, config.axes[k].spread, 0.1 * config.axes[k].spread) << kAxis[k];
    // The leak never exceeds BRIEF's worst case, comes close to it, and has no bias.
    EXPECT_LE(leak_max, config.axes[k].leak_ratio + 1e-12) << kAxis[k];
    EXPECT_GT(leak_max, 0.95 * config.axes[k].leak_ratio) << kAxis[k];
    EXPECT_NEAR(leak_abs / kSteps, 0.5 * config.axes[k].leak_ratio, 0.1 * config.axes[k].leak_ratio)
        << kAxis[k];
    EXPECT_NEAR(leak_sum / kSteps, 0.0, 0.1 * config.axes[k].leak_ratio) << kAxis[k];
  }
}

TEST(PumaMotion, ASystematicLeakDriftsOneWay) {
  PumaErrorConfig config;
  config.systematic_leak = true;
  config.leak_sign = -1.0;
  PumaMotion arm(config, 9);
  double x = 0.0;
  for (int i = 0; i < 100; ++i) {
    const double leak = arm.execute({0, 0, -0.4, 0, 0, 0})[0];
    EXPECT_LE(leak, 0.0);
    x += leak;
  }
  EXPECT_NEAR(x, -100 * 0.5 * 0.16 * 0.415, 0.15 * 100 * 0.5 * 0.16 * 0.415);
}

// A kinematic leak is linear in the command: Z- drifts one way, Z+ takes it back, and an axis
// not listed keeps its zero-mean leak.
TEST(PumaMotion, AKinematicLeakReversesWithTheStep) {
  PumaErrorConfig config;
  config.leak_sign = 1.0;
  config.kinematic_leak[2] = true;  // Z's leak into X
  PumaMotion arm(config, 11);
  double down = 0.0, up = 0.0, y_leak = 0.0;
  for (int i = 0; i < 100; ++i) {
    const double d = arm.execute({0, 0, -0.4, 0, 0, 0})[0];
    EXPECT_LE(d, 0.0);
    down += d;
  }
  for (int i = 0; i < 100; ++i) {
    const double u = arm.execute({0, 0, 0.4, 0, 0, 0})[0];
    EXPECT_GE(u, 0.0);
    up += u;
  }
  for (int i = 0; i < 200; ++i) y_leak += arm.execute({0, 0.4, 0, 0, 0, 0})[2];
  const double expected = 100 * 0.5 * 0.16 * 0.415;
  EXPECT_NEAR(down, -expected, 0.15 * expected);
  EXPECT_NEAR(up, expected, 0.15 * expected);
  // Y is not kinematic here: its leak into Z averages out (worst 0.64 x 0.376 per step).
  EXPECT_NEAR(y_leak / 200, 0.0, 0.1 * 0.64 * 0.376);
}

TEST(PumaMotion, AReversalLosesTheBacklash) {
  PumaErrorConfig config;
  config.axes[0].spread = 0.0;
  PumaMotion arm(config, 1);
  const double forward = arm.execute({0.4, 0, 0, 0, 0, 0})[0];
  const double back = arm.execute({-0.4, 0, 0, 0, 0, 0})[0];
  const double again = arm.execute({-0.4, 0, 0, 0, 0, 0})[0];
  EXPECT_NEAR(forward, 0.394, 1e-12);
  EXPECT_NEAR(back, -(0.394 - config.backlash_mm), 1e-12);
  EXPECT_NEAR(again, -0.394, 1e-12);
}

TEST(PumaMotion, IsDeterministicForASeedAndAllocatesNothing) {
  PumaMotion a({}, 7), b({}, 7), c({}, 8);
  rac::test::AllocationScope scope;
  bool differs = false;
  for (int i = 0; i < 100; ++i) {
    const PumaMotion::Vector6 cmd{0.4, 0, -0.4, 0, 0, 0.2};
    const auto x = a.execute(cmd), y = b.execute(cmd), z = c.execute(cmd);
    EXPECT_EQ(x, y);
    differs = differs || x != z;
  }
  EXPECT_EQ(scope.count(), 0u);
  EXPECT_TRUE(differs);
}

TEST(PumaMotion, ErrorsOffMovesExactly) {
  PumaErrorConfig config;
  config.errors_enabled = false;
  PumaMotion arm(config, 3);
  const PumaMotion::Vector6 cmd{0.4, -0.2, 0.1, 0.2, 0, -0.2};
  EXPECT_EQ(arm.execute(cmd), cmd);
}

}  // namespace
}  // namespace rac::sim
