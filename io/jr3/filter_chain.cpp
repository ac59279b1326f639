#include "io/jr3/filter_chain.hpp"

#include <cmath>
#include <numbers>

#include "io/jr3/memory_map.hpp"

namespace rac::jr3 {

BiquadCoefficients butterworth_lowpass(double cutoff_hz, double sample_hz) noexcept {
  // Analog prototype H(s) = w^2 / (s^2 + sqrt(2) w s + w^2), w pre-warped; s = 2 fs (z-1)/(z+1).
  const double k = std::tan(std::numbers::pi * cutoff_hz / sample_hz);
  const double k2 = k * k;
  const double norm = 1.0 / (1.0 + std::numbers::sqrt2 * k + k2);
  BiquadCoefficients c;
  c.b0 = k2 * norm;
  c.b1 = 2.0 * c.b0;
  c.b2 = c.b0;
  c.a1 = 2.0 * (k2 - 1.0) * norm;
  c.a2 = (1.0 - std::numbers::sqrt2 * k + k2) * norm;
  return c;
}

double FilterChain::update_rate_hz(int k) noexcept {
  return kSampleRateHz / static_cast<double>(decimation(k));
}
double FilterChain::cutoff_hz(int k) noexcept { return update_rate_hz(k) / 16.0; }
std::uint32_t FilterChain::decimation(int k) noexcept { return 1u << (2 * (k - 1)); }

FilterChain::FilterChain() noexcept {
  for (int k = 1; k <= kStages; ++k) {
    stages_[k - 1].c = butterworth_lowpass(cutoff_hz(k), update_rate_hz(k));
  }
  reset(Channels::Zero());
}

void FilterChain::update(Stage& s, const Channels& x) noexcept {
  const Channels y = s.c.b0 * x + s.c.b1 * s.x1 + s.c.b2 * s.x2 - s.c.a1 * s.y1 - s.c.a2 * s.y2;
  s.x2 = s.x1;
  s.x1 = x;
  s.y2 = s.y1;
  s.y1 = y;
}

std::uint32_t FilterChain::step(const Channels& filter0) noexcept {
  ++samples_;
  std::uint32_t updated = 0;
  const Channels* input = &filter0;
  for (int k = 1; k <= kStages; ++k) {
    if (samples_ % decimation(k) != 0) break;  // later stages update even more rarely
    update(stages_[k - 1], *input);
    input = &stages_[k - 1].y1;
    updated |= 1u << (k - 1);
  }
  return updated;
}

void FilterChain::shift(const Channels& c) noexcept {
  for (auto& s : stages_) {
    s.x1 -= c;
    s.x2 -= c;
    s.y1 -= c;
    s.y2 -= c;
  }
}

void FilterChain::transform(const Eigen::Matrix<double, 6, 6>& m) noexcept {
  for (auto& s : stages_) {
    s.x1 = (m * s.x1.matrix()).array();
    s.x2 = (m * s.x2.matrix()).array();
    s.y1 = (m * s.y1.matrix()).array();
    s.y2 = (m * s.y2.matrix()).array();
  }
}

void FilterChain::reset(const Channels& value) noexcept {
  for (auto& s : stages_) {
    s.x1 = s.x2 = s.y1 = s.y2 = value;
  }
}

}  // namespace rac::jr3
