#include "io/sim/section.hpp"

#include <array>
#include <cmath>
#include <numbers>

namespace rac::sim {

std::string_view to_string(SectionKind kind) noexcept {
  switch (kind) {
    case SectionKind::kCircular:
      return "circular";
    case SectionKind::kSquare:
      return "square";
    case SectionKind::kRadiusedSquare:
      return "radiused-square";
  }
  return "?";
}

Section::Section(SectionKind kind, double half_size_mm, double corner_radius_mm) noexcept
    : kind_(kind),
      a_(half_size_mm),
      rho_(kind == SectionKind::kRadiusedSquare ? corner_radius_mm : 0.0) {}

SectionDistance Section::chebyshev_square(const Eigen::Vector2d& p, double half) const noexcept {
  const double ax = std::abs(p.x());
  const double ay = std::abs(p.y());
  if (ax >= ay) {
    return {ax - half, {p.x() >= 0.0 ? 1.0 : -1.0, 0.0}};
  }
  return {ay - half, {0.0, p.y() >= 0.0 ? 1.0 : -1.0}};
}

SectionDistance Section::distance(const Eigen::Vector2d& p, double grow_mm) const noexcept {
  switch (kind_) {
    case SectionKind::kCircular: {
      const double r = p.norm();
      if (r < 1e-12) return {-(a_ + grow_mm), {1.0, 0.0}};
      return {r - (a_ + grow_mm), p / r};
    }
    case SectionKind::kSquare:
      return chebyshev_square(p, a_ + grow_mm);
    case SectionKind::kRadiusedSquare: {
      const double c = a_ - rho_;
      if (p.x() > c && p.y() > c) {
        const Eigen::Vector2d q = p - Eigen::Vector2d(c, c);
        const double r = q.norm();
        if (r < 1e-12) return {-(rho_ + grow_mm), {std::sqrt(0.5), std::sqrt(0.5)}};
        return {r - (rho_ + grow_mm), q / r};
      }
      return chebyshev_square(p, a_ + grow_mm);
    }
  }
  return {0.0, {1.0, 0.0}};
}

std::optional<SectionDistance> Section::mitre_partner(const Eigen::Vector2d& p,
                                                      double grow_mm) const noexcept {
  if (kind_ == SectionKind::kCircular) return std::nullopt;
  if (kind_ == SectionKind::kRadiusedSquare && p.x() > a_ - rho_ && p.y() > a_ - rho_)
    return std::nullopt;
  const double half = a_ + grow_mm;
  const double ax = std::abs(p.x());
  const double ay = std::abs(p.y());
  if (ax >= ay) return SectionDistance{ay - half, {0.0, p.y() >= 0.0 ? 1.0 : -1.0}};
  return SectionDistance{ax - half, {p.x() >= 0.0 ? 1.0 : -1.0, 0.0}};
}

double Section::perimeter_mm(double grow_mm) const noexcept {
  const double h = a_ + grow_mm;
  switch (kind_) {
    case SectionKind::kCircular:
      return 2.0 * std::numbers::pi * h;
    case SectionKind::kSquare:
      return 8.0 * h;
    case SectionKind::kRadiusedSquare: {
      const double c = a_ - rho_;
      return (h + c) * 2.0 + 4.0 * h + 0.5 * std::numbers::pi * (rho_ + grow_mm);
    }
  }
  return 0.0;
}

// Arc-length parametrisation, counter-clockwise from the (+h, -h) corner for the square
// shapes: right side, rounded corner (radiused square only), top, left, bottom.
Eigen::Vector2d Section::point_at(double s, double grow_mm) const noexcept {
  const double h = a_ + grow_mm;
  if (kind_ == SectionKind::kCircular) {
    const double angle = s / h;
    return {h * std::cos(angle), h * std::sin(angle)};
  }
  const double c = kind_ == SectionKind::kSquare ? h : a_ - rho_;
  const double arc_r = kind_ == SectionKind::kSquare ? 0.0 : rho_ + grow_mm;
  const std::array<double, 5> lengths{h + c, 0.5 * std::numbers::pi * arc_r, c + h, 2.0 * h,
                                      2.0 * h};
  if (s < lengths[0]) return {h, -h + s};
  s -= lengths[0];
  if (s < lengths[1]) {
    const double angle = s / arc_r;
    return {c + arc_r * std::cos(angle), c + arc_r * std::sin(angle)};
  }
  s -= lengths[1];
  if (s < lengths[2]) return {c - s, h};
  s -= lengths[2];
  if (s < lengths[3]) return {-h, h - s};
  s -= lengths[3];
  return {-h + s, -h};
}

void Section::outline(int count, double grow_mm, std::vector<Eigen::Vector2d>& out) const {
  const double h = a_ + grow_mm;
  if (kind_ == SectionKind::kCircular) {
    for (int k = 0; k < count; ++k) {
      out.push_back(point_at(2.0 * std::numbers::pi * h * k / count, grow_mm));
    }
    return;
  }
  // Square shapes: sample each straight side and the arc separately, each from its start, so
  // every corner is a sample; the counts are proportional to the lengths.
  const double c = kind_ == SectionKind::kSquare ? h : a_ - rho_;
  const double arc_r = kind_ == SectionKind::kSquare ? 0.0 : rho_ + grow_mm;
  const std::array<double, 5> lengths{h + c, 0.5 * std::numbers::pi * arc_r, c + h, 2.0 * h,
                                      2.0 * h};
  const double total = perimeter_mm(grow_mm);
  double start = 0.0;
  int used = 0;
  for (std::size_t seg = 0; seg < lengths.size(); ++seg) {
    int n = seg + 1 == lengths.size() ? count - used
                                      : static_cast<int>(std::lround(count * lengths[seg] / total));
    if (lengths[seg] <= 0.0) n = 0;
    for (int k = 0; k < n; ++k) {
      out.push_back(point_at(start + lengths[seg] * k / n, grow_mm));
    }
    used += n;
    start += lengths[seg];
  }
}

}  // namespace rac::sim
