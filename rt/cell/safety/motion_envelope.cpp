#include "rt/cell/safety/motion_envelope.hpp"

#include <algorithm>
#include <cmath>

namespace rac::cell {

const char* to_string(EnvelopeBreach::Axis axis) noexcept {
  switch (axis) {
    case EnvelopeBreach::Axis::kLateral:
      return "lateral";
    case EnvelopeBreach::Axis::kUp:
      return "up";
    case EnvelopeBreach::Axis::kDown:
      return "down";
    case EnvelopeBreach::Axis::kRotation:
      return "rotation";
  }
  return "unknown";
}

std::optional<EnvelopeBreach> MotionEnvelope::check(const Pose& target) const noexcept {
  using Axis = EnvelopeBreach::Axis;
  const Pose d = target - origin_;
  const double lateral = std::max(std::abs(d[0]), std::abs(d[1]));
  if (!(lateral <= config_.lateral_mm))
    return EnvelopeBreach{Axis::kLateral, lateral, config_.lateral_mm};
  if (!(d[2] <= config_.up_mm)) return EnvelopeBreach{Axis::kUp, d[2], config_.up_mm};
  if (!(-d[2] <= config_.down_mm)) return EnvelopeBreach{Axis::kDown, -d[2], config_.down_mm};
  const double rotation = std::sqrt(d[3] * d[3] + d[4] * d[4] + d[5] * d[5]);
  if (!(rotation <= config_.rotation_deg)) {
    return EnvelopeBreach{Axis::kRotation, rotation, config_.rotation_deg};
  }
  return std::nullopt;  // the negated comparisons also refuse a NaN target
}

}  // namespace rac::cell
