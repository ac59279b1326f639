#pragma once
// Non-idealities and faults the simulated DSP adds to its raw input (BRIEF: arm chatter noise,
// thermal drift, impact spikes with an under-damped ring), plus channel saturation. Part of
// the DSP emulator; exposed on its own so tests can reason about each effect.
//
// Thread rule: one thread (the DSP loop) calls apply(); the setters are called by the same
// thread between samples (jr3sim's script does that). RT safe: no allocation after
// construction (the random generator is a value member).
#include <cstdint>
#include <random>

#include "io/jr3/memory_map.hpp"

namespace rac::jr3 {

struct Impact {
  Wrench amplitude = Wrench::Zero();  // initial peak [lb, lb·in]
  double duration_s = 0.3;            // the ring has died out (e^-5) after this [s]
  double ring_hz = 20.0;              // frequency of the under-damped ring [Hz]
};

class SensorFaults {
 public:
  explicit SensorFaults(std::uint32_t seed = 1) noexcept : rng_(seed) {}

  /// Gaussian noise, standard deviation per channel [lb, lb·in]; zero turns it off.
  void set_noise(const Wrench& sigma) noexcept { noise_sigma_ = sigma; }
  /// Drift rate per channel [lb/s, lb·in/s]; the accumulated drift stays when the rate is
  /// set back to zero (call clear_drift() to remove it).
  void set_drift_rate(const Wrench& per_second) noexcept { drift_rate_ = per_second; }
  void clear_drift() noexcept { drift_ = Wrench::Zero(); }
  /// Starts an impact spike now (replaces one still ringing).
  void start_impact(const Impact& impact) noexcept;
  /// Holds channel `axis` (0 fx .. 5 mz) at the positive rail of the ADC, or releases it.
  void set_saturated(int axis, bool on) noexcept;
  [[nodiscard]] std::uint8_t saturated_mask() const noexcept { return saturated_; }

  /// raw + drift + noise + impact, for one sample of length `dt_s` [s].
  [[nodiscard]] Wrench apply(const Wrench& raw, double dt_s) noexcept;

 private:
  std::mt19937 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Wrench noise_sigma_ = Wrench::Zero();
  Wrench drift_rate_ = Wrench::Zero();
  Wrench drift_ = Wrench::Zero();
  Impact impact_;
  double impact_t_ = -1;  // time since the impact started [s]; < 0: none
  std::uint8_t saturated_ = 0;
};

}  // namespace rac::jr3
