#include "io/sim/puma_motion.hpp"

#include <algorithm>
#include <cmath>

namespace rac::sim {

PumaMotion::PumaMotion(const PumaErrorConfig& config, std::uint64_t seed) noexcept
    : config_(config), rng_(seed) {}

PumaMotion::Vector6 PumaMotion::execute(const Vector6& commanded) noexcept {
  Vector6 out{};
  if (!config_.errors_enabled) return commanded;
  for (int k = 0; k < 6; ++k) {
    const double c = commanded[k];
    if (c == 0.0) continue;
    const AxisError& e = config_.axes[k];
    const double nominal =
        k < 3 ? config_.nominal_linear_step_mm : config_.nominal_angular_step_deg;
    const double steps = std::abs(c) / nominal;  // commanded size in nominal steps
    const double noise = std::clamp(normal_(rng_), -3.0, 3.0);
    double size = std::max(0.0, steps * e.mean_step + std::sqrt(steps) * e.spread * noise);
    // Backlash: a reversal first takes up the play.
    const int direction = c > 0.0 ? 1 : -1;
    if (last_direction_[k] != 0 && last_direction_[k] != direction) {
      size = std::max(0.0, size - (k < 3 ? config_.backlash_mm : config_.backlash_deg));
    }
    last_direction_[k] = direction;
    out[k] += direction * size;
    if (e.leak_axis >= 0) {
      const double u = uniform_(rng_);
      double share = 2.0 * u - 1.0;
      if (config_.kinematic_leak[k]) {
        share = config_.leak_sign * direction * u;
      } else if (config_.systematic_leak) {
        share = config_.leak_sign * u;
      }
      out[e.leak_axis] += share * e.leak_ratio * size;
    }
  }
  return out;
}

}  // namespace rac::sim
