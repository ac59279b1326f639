#include "io/val/sim/arm_model.hpp"

#include <cmath>
#include <numbers>

namespace rac::val {
namespace {

// Rotates (x, y, z) by the orientation angles (rz about Z, then ry about Y, then rx about X,
// i.e. R = Rz * Ry * Rx) [deg].
void rotate(const Pose& o, double& x, double& y, double& z) noexcept {
  const double k = std::numbers::pi / 180.0;
  const double cx = std::cos(o.rx * k), sx = std::sin(o.rx * k);
  const double cy = std::cos(o.ry * k), sy = std::sin(o.ry * k);
  const double cz = std::cos(o.rz * k), sz = std::sin(o.rz * k);
  const double x1 = x, y1 = cx * y - sx * z, z1 = sx * y + cx * z;        // Rx
  const double x2 = cy * x1 + sy * z1, y2 = y1, z2 = -sy * x1 + cy * z1;  // Ry
  x = cz * x2 - sz * y2;                                                  // Rz
  y = sz * x2 + cz * y2;
  z = z2;
}

Pose offset_pose(const Pose& base, const Increment& v, AlterFrame frame) noexcept {
  double dx = v.dx, dy = v.dy, dz = v.dz;
  if (frame == AlterFrame::kTool) rotate(base, dx, dy, dz);
  return {base.x + dx, base.y + dy, base.z + dz, base.rx + v.drx, base.ry + v.dry, base.rz + v.drz};
}

}  // namespace

void PoseIntegrator::begin_alter(AlterMode) { nominal_ = pose_; }

void PoseIntegrator::apply(const Increment& values, AlterMode mode) {
  if (mode.accumulation == Accumulation::kCumulative) {
    pose_ = offset_pose(pose_, values, mode.frame);
  } else {
    pose_ = offset_pose(nominal_, values, mode.frame);
  }
}

}  // namespace rac::val
