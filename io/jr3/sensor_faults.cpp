#include "io/jr3/sensor_faults.hpp"

#include <cmath>
#include <numbers>

namespace rac::jr3 {

void SensorFaults::start_impact(const Impact& impact) noexcept {
  impact_ = impact;
  impact_t_ = 0;
}

void SensorFaults::set_saturated(int axis, bool on) noexcept {
  if (axis < 0 || axis >= kAxes) return;
  const auto bit = static_cast<std::uint8_t>(1u << axis);
  saturated_ = on ? static_cast<std::uint8_t>(saturated_ | bit)
                  : static_cast<std::uint8_t>(saturated_ & ~bit);
}

Wrench SensorFaults::apply(const Wrench& raw, double dt_s) noexcept {
  drift_ += drift_rate_ * dt_s;
  Wrench out = raw + drift_;
  for (int i = 0; i < kAxes; ++i) {
    if (noise_sigma_[i] > 0) out[i] += noise_sigma_[i] * normal_(rng_);
  }
  if (impact_t_ >= 0) {
    const double tau = impact_.duration_s / 5.0;
    const double ring =
        std::exp(-impact_t_ / tau) * std::cos(2.0 * std::numbers::pi * impact_.ring_hz * impact_t_);
    out += impact_.amplitude * ring;
    impact_t_ += dt_s;
    if (impact_t_ > impact_.duration_s) impact_t_ = -1;
  }
  return out;
}

}  // namespace rac::jr3
