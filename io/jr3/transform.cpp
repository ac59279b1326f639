#include "io/jr3/transform.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

namespace rac::jr3 {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return s;
}

WrenchMatrix rotation(int axis, double degrees) {
  const Eigen::Matrix3d r =
      Eigen::AngleAxisd(degrees * std::numbers::pi / 180.0, Eigen::Vector3d::Unit(axis))
          .toRotationMatrix();
  return wrench_transform(r, Eigen::Vector3d::Zero());
}

WrenchMatrix translation(int axis, double inches) {
  return wrench_transform(Eigen::Matrix3d::Identity(), inches * Eigen::Vector3d::Unit(axis));
}

}  // namespace

WrenchMatrix wrench_transform(const Eigen::Matrix3d& r, const Eigen::Vector3d& p) noexcept {
  // f' = Rᵀ f; m' = Rᵀ (m - p × f)
  WrenchMatrix t = WrenchMatrix::Zero();
  t.topLeftCorner<3, 3>() = r.transpose();
  t.bottomRightCorner<3, 3>() = r.transpose();
  t.bottomLeftCorner<3, 3>() = -r.transpose() * skew(p);
  return t;
}

WrenchMatrix link_matrix(const Link& link) noexcept {
  switch (link.type) {
    case LinkType::kTranslateX:
      return translation(0, link.amount);
    case LinkType::kTranslateY:
      return translation(1, link.amount);
    case LinkType::kTranslateZ:
      return translation(2, link.amount);
    case LinkType::kRotateX:
      return rotation(0, link.amount);
    case LinkType::kRotateY:
      return rotation(1, link.amount);
    case LinkType::kRotateZ:
      return rotation(2, link.amount);
    case LinkType::kNegate: {
      WrenchMatrix t = WrenchMatrix::Identity();
      const auto mask = static_cast<unsigned>(link.amount);
      for (int axis = 0; axis < kAxes; ++axis) {
        if ((mask >> axis) & 1u) t(axis, axis) = -1;
      }
      return t;
    }
    case LinkType::kEnd:
      break;
  }
  return WrenchMatrix::Identity();
}

WrenchMatrix chain_matrix(const Link* links, int count) noexcept {
  WrenchMatrix t = WrenchMatrix::Identity();
  for (int i = 0; i < count && i < kMaxLinks; ++i) {
    if (links[i].type == LinkType::kEnd) break;
    t = link_matrix(links[i]) * t;
  }
  return t;
}

std::array<std::uint16_t, 2> encode_link(const Link& link) noexcept {
  double amount = link.amount;
  switch (link.type) {
    case LinkType::kTranslateX:
    case LinkType::kTranslateY:
    case LinkType::kTranslateZ:
      amount *= kMilsPerInch;
      break;
    case LinkType::kRotateX:
    case LinkType::kRotateY:
    case LinkType::kRotateZ:
      amount *= kRotationUnitsPerDegree;
      break;
    case LinkType::kNegate:
    case LinkType::kEnd:
      break;
  }
  const double clamped = std::clamp(std::round(amount), -32768.0, 32767.0);
  return {static_cast<std::uint16_t>(link.type),
          static_cast<std::uint16_t>(static_cast<std::int16_t>(clamped))};
}

Link decode_link(std::uint16_t type, std::uint16_t amount) noexcept {
  Link link;
  link.type = type <= 7 ? static_cast<LinkType>(type) : LinkType::kEnd;
  const double a = link.type == LinkType::kNegate
                       ? static_cast<double>(amount)
                       : static_cast<double>(static_cast<std::int16_t>(amount));
  switch (link.type) {
    case LinkType::kTranslateX:
    case LinkType::kTranslateY:
    case LinkType::kTranslateZ:
      link.amount = a / kMilsPerInch;
      break;
    case LinkType::kRotateX:
    case LinkType::kRotateY:
    case LinkType::kRotateZ:
      link.amount = a / kRotationUnitsPerDegree;
      break;
    case LinkType::kNegate:
      link.amount = a;
      break;
    case LinkType::kEnd:
      link.amount = 0;
      break;
  }
  return link;
}

}  // namespace rac::jr3
