// The sensor physics: settling of the transient, impacts, noise, drift, gravity, quantisation.
#include <gtest/gtest.h>

#include <cmath>

#include "io/sim/sensor_physics.hpp"
#include "tests/support/alloc_counter.hpp"

namespace rac::sim {
namespace {

SensorPhysicsConfig quiet() {
  SensorPhysicsConfig c;
  c.noise_lb = 0.0;
  c.powered_noise_lb = 0.0;
  c.drift_lb_per_day = 0.0;
  c.load_weight_lb = 0.0;
  c.quantise = false;
  return c;
}

Wrench contact(double fx, double fz, double my) {
  Wrench w;
  w.force_lb = {fx, 0.0, fz};
  w.moment_lbin = {0.0, my, 0.0};
  return w;
}

int samples(double seconds) { return static_cast<int>(seconds * 8000.0); }

TEST(SensorPhysics, AfterAMoveTheReadingSettlesWithin2PercentBy300To400Ms) {
  const auto c = quiet();
  SensorPhysics s(c, 1);
  s.set_static(contact(1.0, 3.0, -1.0), Eigen::Matrix3d::Identity());
  const Wrench next = contact(2.0, 6.0, -2.5);
  s.on_move(next, {0, 0, -0.4}, Eigen::Matrix3d::Identity());
  double worst_early = 0.0, worst_late = 0.0;
  const Eigen::Matrix<double, 6, 1> want =
      (Eigen::Matrix<double, 6, 1>() << next.force_lb, next.moment_lbin).finished();
  for (int i = 1; i <= samples(0.4); ++i) {
    const auto r = s.step();
    const double err = (r - want).cwiseAbs().maxCoeff() / want.cwiseAbs().maxCoeff();
    if (i <= samples(0.1)) worst_early = std::max(worst_early, err);
    if (i >= samples(0.32)) worst_late = std::max(worst_late, err);
  }
  EXPECT_GT(worst_early, 0.2);  // it rings (under-damped), not a step
  EXPECT_LT(worst_late, 0.02);
}

TEST(SensorPhysics, ContactBeginningAddsAnImpactScaledWithSpeed) {
  for (const double speed : {3.0, 5.0}) {
    auto c = quiet();
    c.speed = speed;
    c.move_kick_lb_per_mm = 0.0;
    SensorPhysics s(c, 5);
    s.set_static(Wrench{}, Eigen::Matrix3d::Identity());
    s.on_move(contact(0.0, 2.0, 0.0), {0, 0, -0.4}, Eigen::Matrix3d::Identity());
    double peak = 0.0;
    for (int i = 0; i < samples(0.3); ++i) peak = std::max(peak, s.step()[2]);
    // BRIEF: an impact at speed 5 adds 10-18 lb; here scaled by speed / 5.
    EXPECT_GE(peak - 2.0, 10.0 * speed / 5.0 * 0.95) << speed;
    EXPECT_LE(peak - 2.0, 18.0 * speed / 5.0 * 1.05 + 2.0) << speed;
  }
}

TEST(SensorPhysics, NoiseHasTheConfiguredMagnitudeAndGrowsWhenPoweredAndStretched) {
  auto c = quiet();
  c.noise_lb = 0.01;
  c.powered_noise_lb = 0.02;
  c.stretch_gain = 1.0;
  const auto measure = [&](bool powered, double stretch) {
    SensorPhysics s(c, 9);
    s.set_powered(powered);
    s.set_stretch(stretch);
    double sum2 = 0;
    const int n = 8000;
    for (int i = 0; i < n; ++i) sum2 += std::pow(s.step()[0], 2);
    return std::sqrt(sum2 / n);
  };
  EXPECT_NEAR(measure(false, 0.0), 0.01, 0.001);
  EXPECT_NEAR(measure(true, 0.0), 0.03, 0.003);
  EXPECT_NEAR(measure(true, 1.0), 0.05, 0.005);
}

TEST(SensorPhysics, DriftHasTheConfiguredRate) {
  auto c = quiet();
  c.drift_lb_per_day = 0.5;
  c.drift_acceleration = 86400.0;  // one simulated second is a day
  SensorPhysics s(c, 11);
  for (int i = 0; i < 8000; ++i) (void)s.step();
  const auto d = s.drift();
  for (int k = 0; k < 6; ++k) {
    EXPECT_LE(std::abs(d[k]), 0.5 + 1e-9) << k;
    EXPECT_GE(std::abs(d[k]), 0.25 - 1e-9) << k;
  }
  EXPECT_NEAR(s.drift()[0], s.noiseless()[0], 1e-9);  // nothing else in the reading
}

TEST(SensorPhysics, GravityDependsOnOrientation) {
  auto c = quiet();
  c.load_weight_lb = 1.2;
  c.load_com_mm = 25.4;  // one inch up the tool axis
  SensorPhysics s(c, 2);
  EXPECT_NEAR(s.gravity()[2], -1.2, 1e-12);
  EXPECT_NEAR(s.gravity().tail<3>().norm(), 0.0, 1e-12);
  const Eigen::Matrix3d tilt = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).toRotationMatrix();
  s.set_static(Wrench{}, tilt);
  // Tilted about Y: the weight has an X part in the tool frame and a moment about Y.
  EXPECT_NEAR(s.gravity()[0], 1.2 * std::sin(0.1), 1e-12);
  EXPECT_NEAR(s.gravity()[2], -1.2 * std::cos(0.1), 1e-12);
  EXPECT_NEAR(s.gravity()[4], 1.0 * 1.2 * std::sin(0.1), 1e-12);
}

TEST(SensorPhysics, QuantisesToThe16BitRawGridAndAllocatesNothing) {
  auto c = quiet();
  c.quantise = true;
  SensorPhysics s(c, 3);
  s.set_static(contact(1.23456, 7.654321, -3.3), Eigen::Matrix3d::Identity());
  rac::test::AllocationScope scope;
  for (int i = 0; i < 100; ++i) {
    const auto r = s.step();
    for (int k = 0; k < 6; ++k) {
      const double counts = r[k] / (c.full_scale[k] / 16384.0);
      EXPECT_NEAR(counts, std::round(counts), 1e-6);
    }
  }
  EXPECT_EQ(scope.count(), 0u);
}

}  // namespace
}  // namespace rac::sim
