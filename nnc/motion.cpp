#include "nnc/motion.hpp"

#include <cassert>
#include <cmath>
#include <string>

#include "nnc/errors.hpp"

namespace rac::nnc {
namespace {
constexpr std::array<std::string_view, kMotionCount> kMotionNames = {
    "X+", "X-", "Y+", "Y-", "Z+", "Z-", "Rx+", "Rx-", "Ry+", "Ry-", "Rz+", "Rz-"};
}  // namespace

Motion motion_for(int axis, int sign) noexcept {
  assert(axis >= 0 && axis < 6);
  return static_cast<Motion>(axis * 2 + (sign > 0 ? 0 : 1));
}

std::string_view to_string(Motion m) noexcept { return kMotionNames[index_of(m)]; }

std::optional<Motion> parse_motion(std::string_view text) noexcept {
  for (const Motion m : kAllMotions) {
    if (kMotionNames[index_of(m)] == text) return m;
  }
  return std::nullopt;
}

Eigen::Matrix<double, 6, 1> increment_of(Motion m, const MotionIncrements& sizes) noexcept {
  Eigen::Matrix<double, 6, 1> step = Eigen::Matrix<double, 6, 1>::Zero();
  step[axis_of(m)] = sign_of(m) * (is_linear(m) ? sizes.linear_mm : sizes.angular_deg);
  return step;
}

void validate(const MotionIncrements& sizes) {
  if (!(std::isfinite(sizes.linear_mm) && sizes.linear_mm > 0)) {
    throw ParameterError("motion increment linear_mm must be a finite value > 0, got " +
                         std::to_string(sizes.linear_mm));
  }
  if (!(std::isfinite(sizes.angular_deg) && sizes.angular_deg > 0)) {
    throw ParameterError("motion increment angular_deg must be a finite value > 0, got " +
                         std::to_string(sizes.angular_deg));
  }
}

}  // namespace rac::nnc
