#include "nnc/ft_scaling.hpp"

#include <cmath>
#include <string>

#include "nnc/errors.hpp"

namespace rac::nnc {
namespace {
constexpr std::array<const char*, 6> kAxisNames = {"fx", "fy", "fz", "mx", "my", "mz"};
}  // namespace

ScaledPattern FtScaling::scale(const Wrench& w) const noexcept {
  ScaledPattern out;
  for (int k = 0; k < 6; ++k) {
    if (!std::isfinite(w[k])) {
      out.finite = false;
      out.values[k] = 0.5;
      continue;
    }
    double v = 0.5 + w[k] / (2.0 * full_scale[static_cast<std::size_t>(k)]);
    if (v < 0.0 || v > 1.0) {
      out.clamped_mask = static_cast<std::uint8_t>(out.clamped_mask | (1u << k));
      v = v < 0.0 ? 0.0 : 1.0;
    }
    out.values[k] = v;
  }
  return out;
}

Wrench FtScaling::unscale(const Pattern& p) const noexcept {
  Wrench w;
  for (int k = 0; k < 6; ++k) {
    w[k] = (p[k] - 0.5) * 2.0 * full_scale[static_cast<std::size_t>(k)];
  }
  return w;
}

void validate(const FtScaling& scaling) {
  for (std::size_t k = 0; k < 6; ++k) {
    const double fs = scaling.full_scale[k];
    if (!(std::isfinite(fs) && fs > 0)) {
      throw ParameterError(std::string("F/T full scale of ") + kAxisNames[k] +
                           " must be a finite value > 0, got " + std::to_string(fs));
    }
  }
}

}  // namespace rac::nnc
