#pragma once
// The cross-section of a peg or of a hole: circle, square, or square with one rounded corner.
//
// A section is a 2-D shape in the plane normal to the peg (or hole) axis, centred on the axis.
// It answers two questions the contact model asks thousands of times per probe:
//  - distance(): a signed "distance" of a point to the outline, positive outside, with the
//    outward unit direction. For the circle and the rounded corner it is the Euclidean
//    distance; for the straight sides it is the Chebyshev distance max(|x|,|y|) - a, whose
//    level sets are squares. That is deliberate: the hole's 45° chamfer is the section grown by
//    the chamfer's local width, and a machined chamfer on a square hole is mitered (sharp
//    corners), which is the Chebyshev level set, not the rounded Euclidean one. Inside the
//    shape and near a straight side both agree exactly.
//  - outline(): points on the outline, corners included exactly, for the peg's bottom edge
//    and the hole's rims.
//
// Radiused square: a square of side 2a whose +X+Y corner is a quarter circle of radius rho
// centred at (a - rho, a - rho). With BRIEF's defaults (25 mm side, 12.5 mm radius) the arc is
// centred on the axis, so that quadrant is a quarter disc: the shape is asymmetric, which is
// why its wrench patterns differ between mirror offsets.
//
// Units: mm. Thread rules: immutable after construction; every method is const, noexcept,
// allocation free except outline(), which fills a caller-provided vector (setup time).
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace rac::sim {

enum class SectionKind : std::uint8_t { kCircular, kSquare, kRadiusedSquare };

/// "circular", "square", "radiused-square".
std::string_view to_string(SectionKind kind) noexcept;

/// Signed distance of a point to an outline and the outward unit direction at the nearest
/// outline point (horizontal, in the section's plane).
struct SectionDistance {
  double distance_mm;
  Eigen::Vector2d outward;
};

class Section {
 public:
  /// @param half_size_mm radius (circle) or half side (square shapes), > 0.
  /// @param corner_radius_mm radius of the rounded +X+Y corner (radiused square only),
  ///        0 < rho <= half_size.
  Section(SectionKind kind, double half_size_mm, double corner_radius_mm = 0.0) noexcept;

  [[nodiscard]] SectionKind kind() const noexcept { return kind_; }
  [[nodiscard]] double half_size_mm() const noexcept { return a_; }
  [[nodiscard]] double corner_radius_mm() const noexcept { return rho_; }

  /// Signed distance of (x, y) to the outline grown outward by `grow_mm` (>= 0).
  [[nodiscard]] SectionDistance distance(const Eigen::Vector2d& p,
                                         double grow_mm = 0.0) const noexcept;

  /// At a mitred (sharp) corner, the side distance() did not choose: for a square corner
  /// distance() answers with the nearer-to-outside of the two sides, max(|x|,|y|) - a; this is
  /// the other one, min(|x|,|y|) - a, with its outward direction. A point beyond both sides
  /// of a hole's corner lies past a crease, where the contact model needs both. nullopt where
  /// no mitre is (the circle, the rounded corner).
  [[nodiscard]] std::optional<SectionDistance> mitre_partner(const Eigen::Vector2d& p,
                                                             double grow_mm = 0.0) const noexcept;

  /// Appends `count` points on the outline grown by `grow_mm`, spaced evenly by arc length and
  /// including every corner; the circle starts at angle 0, so 0°, 90°, 180°, 270° are always
  /// samples when count is a multiple of 4. Setup time (allocates).
  void outline(int count, double grow_mm, std::vector<Eigen::Vector2d>& out) const;

  /// Perimeter of the outline grown by `grow_mm` [mm].
  [[nodiscard]] double perimeter_mm(double grow_mm = 0.0) const noexcept;

 private:
  [[nodiscard]] SectionDistance chebyshev_square(const Eigen::Vector2d& p,
                                                 double half) const noexcept;
  [[nodiscard]] Eigen::Vector2d point_at(double s, double grow_mm) const noexcept;

  SectionKind kind_;
  double a_;
  double rho_;
};

}  // namespace rac::sim
