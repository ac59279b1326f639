#pragma once
// Commanded moves for the contact model's tests: a pose from six numbers, and a straight
// descent in equal commanded moves, as ALTER increments would make it.
#include "io/sim/contact_model.hpp"

namespace rac::sim::test {

inline Pose6 pose(double x, double y, double z, double rx = 0, double ry = 0, double rz = 0) {
  return {x, y, z, rx, ry, rz};
}

// Resets the model at `from`, then moves it to `to` in `steps` equal moves.
inline ContactResult descend(ContactModel& m, const Pose6& from, const Pose6& to, int steps) {
  m.reset(from);
  for (int k = 1; k <= steps; ++k) {
    const double t = static_cast<double>(k) / steps;
    m.move_to(pose(from.x_mm + t * (to.x_mm - from.x_mm), from.y_mm + t * (to.y_mm - from.y_mm),
                   from.z_mm + t * (to.z_mm - from.z_mm), to.rx_deg, to.ry_deg, to.rz_deg));
  }
  return m.result();
}

}  // namespace rac::sim::test
