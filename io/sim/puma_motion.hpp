#pragma once
// The PUMA 761's motion errors under ALTER (BRIEF's measured table), applied to every
// commanded increment.
//
// Model, per axis k of the increment (x, y, z [mm], rx, ry, rz [deg]):
//  - size: the measured mean step over the nominal step the NNC commands (0.4 mm, 0.2 deg)
//    scales the commanded value; the measured spread (one standard deviation) is drawn as
//    Gaussian noise proportional to |commanded| / nominal, clipped at 3 sigma;
//  - cross coupling: BRIEF gives the worst leak of each axis into one other axis as a ratio of
//    the step's number (mm/mm, mm/deg, deg/deg); the leak of one step is drawn uniformly in
//    [-worst, +worst] (default: the worst of 10 such steps is ~0.9 worst, as measured; over an
//    insertion the leaks add like a random walk), or, with systematic_leak, in [0, worst] with
//    leak_sign (a kinematic error that drifts the same way every step: much harder), or, for
//    the axes in kinematic_leak, in [0, worst] * leak_sign * the step's sign: an error linear
//    in the command, as a misaligned axis gives (Z- drifts one way, Z+ back the other);
//  - backlash: when an axis reverses, the first `backlash` of motion is lost in the gears.
// The encoders do not see these errors (the joint servo settles where its model says; the
// errors are in gearing, backlash and the kinematic model): VAL reports the commanded path.
//
// Thread rules: one thread; execute() is RT safe (no allocation, no lock). Deterministic for
// a seed.
#include <array>
#include <cstdint>
#include <random>

namespace rac::sim {

/// One axis of BRIEF's table.
struct AxisError {
  double mean_step;   ///< measured mean of one step [mm] or [deg]
  double spread;      ///< one standard deviation [mm] or [deg]
  int leak_axis;      ///< 0..5 (x y z rx ry rz), -1 none
  double leak_ratio;  ///< worst leaked size per unit of the step (BRIEF's percentage / 100)
};

struct PumaErrorConfig {
  double nominal_linear_step_mm = 0.4;  ///< what one commanded primitive step is
  double nominal_angular_step_deg = 0.2;
  std::array<AxisError, 6> axes{{
      {0.394, 0.064, 2, 0.28},  // X: 28% into Z
      {0.376, 0.084, 2, 0.64},  // Y: 64% into Z
      {0.415, 0.055, 0, 0.16},  // Z: 16% into X
      {0.168, 0.037, 2, 1.16},  // Rx: 116% into Z (mm per deg)
      {0.211, 0.016, 2, 0.37},  // Ry: 37% into Z
      {0.218, 0.012, 3, 0.31},  // Rz: 31% into Rx
  }};
  bool systematic_leak = false;  ///< leaks in [0, worst] * leak_sign, not [-worst, worst]
  double leak_sign = 1.0;        ///< sign of every leak when systematic (+1 or -1)
  /// Per commanded axis (x y z rx ry rz): its leak is linear in the step (reverses with it),
  /// in [0, worst] * leak_sign * sign(step), whatever systematic_leak says for the others.
  std::array<bool, 6> kinematic_leak{};
  double backlash_mm = 0.05;   ///< lost at a reversal of a linear axis
  double backlash_deg = 0.02;  ///< lost at a reversal of a rotation axis
  bool errors_enabled = true;  ///< false: the arm moves exactly as commanded
};

class PumaMotion {
 public:
  using Vector6 = std::array<double, 6>;

  PumaMotion(const PumaErrorConfig& config, std::uint64_t seed) noexcept;

  /// The motion the arm really makes for a commanded increment [mm, deg]. RT safe.
  [[nodiscard]] Vector6 execute(const Vector6& commanded) noexcept;

  /// Forgets the gear state (after a HOME: every axis approached from the same side).
  void reset_backlash() noexcept { last_direction_.fill(0); }

  [[nodiscard]] const PumaErrorConfig& config() const noexcept { return config_; }

 private:
  PumaErrorConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  std::array<int, 6> last_direction_{};  // -1, 0, +1
};

}  // namespace rac::sim
