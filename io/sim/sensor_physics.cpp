#include "io/sim/sensor_physics.hpp"

#include <algorithm>
#include <cmath>

namespace rac::sim {
namespace {

Wrench6 as_vector(const Wrench& w) {
  Wrench6 v;
  v << w.force_lb, w.moment_lbin;
  return v;
}

}  // namespace

SensorPhysics::SensorPhysics(const SensorPhysicsConfig& config, std::uint64_t seed) noexcept
    : config_(config), rng_(seed) {
  omega_ = 2.0 * kPi * config.natural_hz;
  const double zeta = config.damping;
  omega_d_ = omega_ * std::sqrt(1.0 - zeta * zeta);
  const double t_peak = std::atan2(omega_d_, zeta * omega_) / omega_d_;
  peak_factor_ = std::exp(-zeta * omega_ * t_peak) * std::sin(omega_d_ * t_peak);
  dt_ = 1.0 / config.sample_rate_hz;
  for (int k = 0; k < 6; ++k) {
    drift_direction_[k] = uniform_(rng_) < 0.5 ? -1.0 : 1.0;
    drift_direction_[k] *= 0.5 + 0.5 * uniform_(rng_);  // each channel its own rate <= max
  }
  set_gravity(Eigen::Matrix3d::Identity());
}

void SensorPhysics::set_gravity(const Eigen::Matrix3d& r) noexcept {
  const Eigen::Vector3d force = r.transpose() * Eigen::Vector3d(0, 0, -config_.load_weight_lb);
  const Eigen::Vector3d com(0, 0, config_.load_com_mm / kMmPerInch);
  gravity_ << force, com.cross(force);
}

void SensorPhysics::set_static(const Wrench& contact, const Eigen::Matrix3d& r) noexcept {
  target_ = as_vector(contact);
  ring_ = target_;
  ring_rate_.setZero();
  set_gravity(r);
}

void SensorPhysics::on_move(const Wrench& contact, const Eigen::Vector3d& motion_mm,
                            const Eigen::Matrix3d& r) noexcept {
  const Wrench6 next = as_vector(contact);
  const bool began = target_.head<3>().norm() < config_.contact_threshold_lb &&
                     next.head<3>().norm() >= config_.contact_threshold_lb;
  // Inertia: the move itself rings the force channels along the motion.
  const Eigen::Vector3d kick = r.transpose() * motion_mm * config_.move_kick_lb_per_mm;
  ring_rate_.head<3>() += kick * omega_d_ / peak_factor_;
  if (began) {
    const double at_speed_5 =
        config_.impact_min_lb + (config_.impact_max_lb - config_.impact_min_lb) * uniform_(rng_);
    const double peak = at_speed_5 * config_.speed / 5.0;
    const Eigen::Vector3d dir = next.head<3>().normalized();
    ring_rate_.head<3>() += dir * peak * omega_d_ / peak_factor_;
  }
  target_ = next;
  set_gravity(r);
}

Wrench6 SensorPhysics::drift() const noexcept {
  const double days = time_s() * config_.drift_acceleration / 86400.0;
  return drift_direction_ * config_.drift_lb_per_day * days;
}

Wrench6 SensorPhysics::noiseless() const noexcept { return ring_ + gravity_ + drift(); }

Wrench6 SensorPhysics::step() noexcept {
  // Semi-implicit Euler of x'' = w²(target - x) - 2 zeta w x' (w dt = 0.008: accurate).
  const double w2 = omega_ * omega_;
  const double c = 2.0 * config_.damping * omega_;
  ring_rate_ += dt_ * (w2 * (target_ - ring_) - c * ring_rate_);
  ring_ += dt_ * ring_rate_;
  ++samples_;
  const double sigma =
      config_.noise_lb +
      (powered_ ? config_.powered_noise_lb * (1.0 + config_.stretch_gain * stretch_) : 0.0);
  Wrench6 out = noiseless();
  for (int k = 0; k < 6; ++k) {
    out[k] += sigma * normal_(rng_);
    if (config_.quantise) {
      const double lsb = config_.full_scale[k] / 16384.0;
      out[k] = std::clamp(std::round(out[k] / lsb), -32768.0, 32767.0) * lsb;
    }
  }
  return out;
}

}  // namespace rac::sim
