#pragma once
// What the JR3 really reads, sample by sample at 8 kHz, for the contact wrench the contact
// model computes: the raw input of the DSP emulation (io/jr3/dsp_emulator.hpp).
//
// reading(t) = ring(t) + gravity(R) + drift(t) + noise, quantised:
//  - ring: each of the six channels follows the static contact wrench through an
//    under-damped second-order response (natural frequency 10 Hz, damping 0.22: the arm and
//    gripper's lowest mode, BRIEF's 5-25 Hz), so after every move the reading rings and is
//    within 2% of its new static value by ~0.3 s (envelope e^(-zeta w t)/sqrt(1-zeta²)).
//    Every move also kicks the force channels along the motion (inertia of the gripper and
//    peg), and contact beginning adds an impact: a velocity impulse along the contact force
//    whose first peak is impact_lb, drawn in BRIEF's [10, 18] lb at speed 5 and scaled by the
//    approach speed (VAL speed 3 by default).
//  - gravity: the gripper and peg weigh `load_weight_lb` with their centre of mass
//    `load_com_mm` up the tool axis from the tip; in the tool frame the sensor reads the
//    weight's force R^T (0, 0, -W) and its moment about the tip. A tare in one orientation
//    leaves the orientation-dependent rest.
//  - drift: thermal, a straight line per channel with a random direction (seeded), of
//    magnitude drift_lb_per_day (forces, lb; moments the same number in lb·in) per 24 h,
//    times drift_acceleration (so a test can live a day in a second).
//  - noise: white, Gaussian, one standard deviation noise_lb when the arm is unpowered and
//    noise_lb + powered_noise_lb * (1 + stretch_gain * stretch) when powered (arm chatter, worse
//    with the arm stretched: stretch in [0, 1]).
//  - quantisation: 16-bit, on the DSP's raw grid (16384 counts = the channel's default full
//    scale, as io/jr3 models the ADC), so the DSP's own conversion of this value is exact.
//
// Sign convention: the wrench the environment exerts on the peg, in the tool frame, about
// the tip (the sensor frame is moved there by the JR3 transform). Units lb, lb·in.
// Thread rules: one thread; step() is RT safe (no allocation, no lock, no syscall).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <random>

#include "io/sim/pose.hpp"

namespace rac::sim {

struct SensorPhysicsConfig {
  double sample_rate_hz = 8000.0;
  double natural_hz = 10.0;
  double damping = 0.22;
  double move_kick_lb_per_mm = 0.5;  ///< ring amplitude per mm of motion (inertia)
  double impact_min_lb = 10.0;       ///< at speed 5 (BRIEF)
  double impact_max_lb = 18.0;
  double speed = 3.0;                  ///< VAL's speed setting of the approach
  double contact_threshold_lb = 0.05;  ///< static |F| above this counts as contact
  double noise_lb = 0.005;
  double powered_noise_lb = 0.02;
  double stretch_gain = 1.0;
  double drift_lb_per_day = 0.5;
  double drift_acceleration = 1.0;
  double load_weight_lb = 1.2;
  double load_com_mm = 60.0;
  bool quantise = true;
  /// Default full scales of the DSP's raw grid: fx fy fz [lb], mx my mz [lb·in].
  std::array<double, 6> full_scale{25, 25, 50, 50, 50, 50};
};

using Wrench6 = Eigen::Matrix<double, 6, 1>;  ///< fx fy fz [lb], mx my mz [lb·in]

class SensorPhysics {
 public:
  SensorPhysics(const SensorPhysicsConfig& config, std::uint64_t seed) noexcept;

  /// A move happened: `contact` is the new static contact wrench (tool frame), `motion_mm`
  /// the move's translation (world), `tool_rotation` the peg's actual orientation. RT safe.
  void on_move(const Wrench& contact, const Eigen::Vector3d& motion_mm,
               const Eigen::Matrix3d& tool_rotation) noexcept;
  /// Sets the static contact wrench without a move (PLACE, HOME): no ring, no impact.
  void set_static(const Wrench& contact, const Eigen::Matrix3d& tool_rotation) noexcept;

  void set_powered(bool powered) noexcept { powered_ = powered; }
  void set_stretch(double stretch) noexcept { stretch_ = stretch; }

  /// Advances one sample period and returns the raw reading (lb, lb·in). RT safe.
  [[nodiscard]] Wrench6 step() noexcept;

  /// The reading without noise and quantisation (for tests and telemetry).
  [[nodiscard]] Wrench6 noiseless() const noexcept;
  /// Thermal drift now.
  [[nodiscard]] Wrench6 drift() const noexcept;
  /// The gravity part for the current orientation.
  [[nodiscard]] const Wrench6& gravity() const noexcept { return gravity_; }
  /// Simulated time since construction [s].
  [[nodiscard]] double time_s() const noexcept {
    return static_cast<double>(samples_) / config_.sample_rate_hz;
  }
  [[nodiscard]] const SensorPhysicsConfig& config() const noexcept { return config_; }
  /// The first peak of an impulse response relative to v0 / omega_d (used to scale impacts).
  [[nodiscard]] double impulse_peak_factor() const noexcept { return peak_factor_; }

 private:
  void set_gravity(const Eigen::Matrix3d& tool_rotation) noexcept;

  SensorPhysicsConfig config_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  double omega_;        // natural [rad/s]
  double omega_d_;      // damped [rad/s]
  double peak_factor_;  // first peak of x for v0 = omega_d, x0 = 0
  double dt_;
  Wrench6 target_ = Wrench6::Zero();  // static contact wrench
  Wrench6 ring_ = Wrench6::Zero();    // the responding reading (contact part)
  Wrench6 ring_rate_ = Wrench6::Zero();
  Wrench6 gravity_ = Wrench6::Zero();
  Wrench6 drift_direction_ = Wrench6::Zero();
  bool powered_ = false;
  double stretch_ = 0.0;
  std::uint64_t samples_ = 0;
};

}  // namespace rac::sim
