#pragma once
// The wrench type shared by the whole cell, and its magnitude.
//
// Sign convention (project-wide): the wrench is what the ENVIRONMENT exerts on the peg,
// expressed in the tool frame (Z up, insertion along Z-), about the centre of the peg tip.
// Pressing the peg down onto a surface gives fz > 0; a wall that pushes the peg toward +X
// gives fx > 0.
#include <Eigen/Core>

namespace rac::nnc {

/// fx fy fz [lb], mx my mz [lb·in], in that order.
using Wrench = Eigen::Matrix<double, 6, 1>;

/// A wrench from its six components, in the order above (tests and tools; the cell's data
/// path fills wrenches from the sensor).
inline Wrench wrench_of(double fx, double fy, double fz, double mx = 0, double my = 0,
                        double mz = 0) {
  Wrench w;
  w << fx, fy, fz, mx, my, mz;
  return w;
}

/// F = sqrt(fx² + fy² + fz² + mx² + my² + mz²), the cell's contact-force measure (BRIEF: the
/// original mixes lb and lb·in in one norm; so do we). Real-time safe.
inline double wrench_magnitude(const Wrench& w) noexcept { return w.norm(); }

}  // namespace rac::nnc
