#include "rt/cell/insertion/contact_cues.hpp"

#include <algorithm>
#include <cmath>

namespace rac::cell {
namespace {
constexpr double kReliefMinLateralLb = 1.0;
constexpr double kReliefMinRatio =
    0.3;  // lateral/fz: sliding friction on a flat face gives ~0.3 at most
constexpr double kTwistMinLbIn = 1.0;
constexpr double kTwistMinRatio = 0.5;  // |mz| [lb·in] / lateral push [lb]
constexpr double kDirectionLb = 0.3;    // a component this large has a meaningful sign
}  // namespace

bool has_lateral_cue(const Wrench& w, double min_lateral_lb, double min_ratio) {
  const double lateral = std::hypot(w[0], w[1]);
  const double fz = std::max(w[2], 0.0);
  const double moment = std::max({std::fabs(w[3]), std::fabs(w[4]), std::fabs(w[5])});
  return (lateral > min_lateral_lb && lateral > min_ratio * fz) || moment > 2.0 * min_lateral_lb;
}

std::optional<nnc::Motion> lateral_relief(const Wrench& w) {
  const double lateral = std::hypot(w[0], w[1]);
  if (lateral < kReliefMinLateralLb || lateral < kReliefMinRatio * std::max(w[2], 0.0)) {
    return std::nullopt;
  }
  return std::fabs(w[0]) >= std::fabs(w[1]) ? nnc::motion_for(0, w[0] >= 0 ? +1 : -1)
                                            : nnc::motion_for(1, w[1] >= 0 ? +1 : -1);
}

std::optional<nnc::Motion> twist_relief(const Wrench& w) {
  const double mz = w[5];
  if (std::fabs(mz) < kTwistMinLbIn || std::fabs(mz) < kTwistMinRatio * std::hypot(w[0], w[1])) {
    return std::nullopt;
  }
  return nnc::motion_for(5, mz >= 0 ? +1 : -1);
}

bool moves_with_the_cue(nnc::Motion motion, const Wrench& w) {
  const int axis = nnc::axis_of(motion);
  const int sign = nnc::sign_of(motion);
  if (axis > 1) return true;
  const double force = axis == 0 ? w[0] : w[1];
  const double moment = axis == 0 ? w[4] : -w[3];
  return (std::fabs(force) > kDirectionLb && force * sign > 0) ||
         (std::fabs(moment) > kDirectionLb && moment * sign > 0);
}

}  // namespace rac::cell
