#pragma once
// Poses and wrenches of the simulated cell.
//
// Pose6 is what an operator and VAL speak: x, y, z [mm] of the peg tip's centre (world frame:
// origin at the centre of the hole's top face, Z up) and rx, ry, rz [deg], fixed-axis angles
// applied in the order X, then Y, then Z: R = Rz(rz) * Ry(ry) * Rx(rx). So a peg whose axis
// (+Z from its tip) leans toward +X has ry > 0.
//
// Wrench: force [lb] and moment [lb·in], about the centre of the peg's tip. Internally the
// contact model works in mm, lb, lb·mm and radians; the conversions live here.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace rac::sim {

constexpr double kMmPerInch = 25.4;
constexpr double kPi = 3.14159265358979323846;
constexpr double kRadPerDeg = kPi / 180.0;

struct Pose6 {
  double x_mm = 0.0, y_mm = 0.0, z_mm = 0.0;
  double rx_deg = 0.0, ry_deg = 0.0, rz_deg = 0.0;

  [[nodiscard]] Eigen::Vector3d position() const noexcept { return {x_mm, y_mm, z_mm}; }
  [[nodiscard]] Eigen::Vector3d angles_deg() const noexcept { return {rx_deg, ry_deg, rz_deg}; }
};

/// R = Rz * Ry * Rx of the pose's angles.
[[nodiscard]] inline Eigen::Matrix3d rotation_of(const Pose6& p) noexcept {
  return (Eigen::AngleAxisd(p.rz_deg * kRadPerDeg, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(p.ry_deg * kRadPerDeg, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(p.rx_deg * kRadPerDeg, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

/// The inverse of rotation_of for |ry| < 90°.
[[nodiscard]] inline Pose6 pose_of(const Eigen::Vector3d& position_mm,
                                   const Eigen::Matrix3d& r) noexcept {
  Pose6 p;
  p.x_mm = position_mm.x();
  p.y_mm = position_mm.y();
  p.z_mm = position_mm.z();
  p.ry_deg = -std::asin(std::clamp(r(2, 0), -1.0, 1.0)) / kRadPerDeg;
  p.rx_deg = std::atan2(r(2, 1), r(2, 2)) / kRadPerDeg;
  p.rz_deg = std::atan2(r(1, 0), r(0, 0)) / kRadPerDeg;
  return p;
}

/// Rotation vector (axis * angle [rad]) of a rotation matrix.
[[nodiscard]] inline Eigen::Vector3d rotation_vector(const Eigen::Matrix3d& r) noexcept {
  const Eigen::AngleAxisd aa(r);
  return aa.axis() * aa.angle();
}

/// Rotation matrix of a rotation vector [rad].
[[nodiscard]] inline Eigen::Matrix3d rotation_matrix(const Eigen::Vector3d& v) noexcept {
  const double angle = v.norm();
  if (angle < 1e-15) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, v / angle).toRotationMatrix();
}

/// What the environment exerts on the peg, about the centre of its tip.
struct Wrench {
  Eigen::Vector3d force_lb = Eigen::Vector3d::Zero();
  Eigen::Vector3d moment_lbin = Eigen::Vector3d::Zero();

  [[nodiscard]] double fx() const noexcept { return force_lb.x(); }
  [[nodiscard]] double fy() const noexcept { return force_lb.y(); }
  [[nodiscard]] double fz() const noexcept { return force_lb.z(); }
  [[nodiscard]] double mx() const noexcept { return moment_lbin.x(); }
  [[nodiscard]] double my() const noexcept { return moment_lbin.y(); }
  [[nodiscard]] double mz() const noexcept { return moment_lbin.z(); }
  /// The component k (0..5: fx fy fz mx my mz).
  [[nodiscard]] double operator[](int k) const noexcept {
    return k < 3 ? force_lb[k] : moment_lbin[k - 3];
  }
  /// sqrt(fx²+fy²+fz²+mx²+my²+mz²), the NNC's F (BRIEF).
  [[nodiscard]] double magnitude() const noexcept {
    return std::sqrt(force_lb.squaredNorm() + moment_lbin.squaredNorm());
  }
};

}  // namespace rac::sim
