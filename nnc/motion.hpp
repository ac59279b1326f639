#pragma once
// The 12 primitive motions of the cell and the size of one increment of each.
//
// A primitive motion is one ALTER increment along or about one tool-frame axis (tool frame:
// Z up, insertion along Z-). The NNC chooses one per step; the ALTER scheduler sends it as a
// 6-vector increment [mm, mm, mm, deg, deg, deg].
//
// Thread rules: everything here is a pure function or a plain value: callable from any thread,
// no allocation, no blocking (parse_motion takes a string_view and does not allocate).
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace rac::nnc {

/// Wire-stable values (they index the ART_b one-hot code and appear in files by name).
enum class Motion : std::uint8_t {
  kXPlus = 0,
  kXMinus = 1,
  kYPlus = 2,
  kYMinus = 3,
  kZPlus = 4,
  kZMinus = 5,
  kRxPlus = 6,
  kRxMinus = 7,
  kRyPlus = 8,
  kRyMinus = 9,
  kRzPlus = 10,
  kRzMinus = 11,
};

inline constexpr std::size_t kMotionCount = 12;

/// Every motion in enum order (X+ X- Y+ Y- Z+ Z- Rx+ Rx- Ry+ Ry- Rz+ Rz-).
inline constexpr std::array<Motion, kMotionCount> kAllMotions = {
    Motion::kXPlus,  Motion::kXMinus,  Motion::kYPlus,  Motion::kYMinus,
    Motion::kZPlus,  Motion::kZMinus,  Motion::kRxPlus, Motion::kRxMinus,
    Motion::kRyPlus, Motion::kRyMinus, Motion::kRzPlus, Motion::kRzMinus};

/// The insertion direction of the cell (always vertical, downwards).
inline constexpr Motion kInsertionMotion = Motion::kZMinus;

/// Index 0..11 of a motion (its position in the one-hot code).
constexpr std::size_t index_of(Motion m) noexcept { return static_cast<std::size_t>(m); }

/// Axis of the 6-vector a motion acts on: 0..2 = X, Y, Z (linear), 3..5 = Rx, Ry, Rz.
constexpr int axis_of(Motion m) noexcept { return static_cast<int>(index_of(m) / 2); }

/// +1 for the X+ ... Rz+ motions, -1 for the minus ones.
constexpr int sign_of(Motion m) noexcept { return index_of(m) % 2 == 0 ? +1 : -1; }

/// True for translations (X, Y, Z), false for rotations.
constexpr bool is_linear(Motion m) noexcept { return axis_of(m) < 3; }

/// True for Z+ and Z- (the insertion axis: such pairs are never learnt, see selection.hpp).
constexpr bool is_along_insertion_axis(Motion m) noexcept { return axis_of(m) == 2; }

/// The motion along/about `axis` (0..5) with `sign` (> 0 plus, otherwise minus).
/// Precondition: 0 <= axis < 6 (checked by assert).
Motion motion_for(int axis, int sign) noexcept;

/// The opposite motion (X+ <-> X-, ...).
constexpr Motion opposite(Motion m) noexcept { return static_cast<Motion>(index_of(m) ^ 1u); }

/// "X+", "X-", ..., "Rz-". The returned view points to static storage.
std::string_view to_string(Motion m) noexcept;

/// Inverse of to_string(); exact and case-sensitive ("Rz-", not "rz-"). nullopt if unknown.
std::optional<Motion> parse_motion(std::string_view text) noexcept;

/// Size of one increment, configurable (the integration fills it from the cell's TOML).
/// Defaults from BRIEF, "Arm motion": measured X 0.394, Y 0.376, Z 0.415 mm; Rx 0.168,
/// Ry 0.211, Rz 0.218 deg, i.e. ~0.4 mm linear and ~0.2 deg angular.
struct MotionIncrements {
  double linear_mm = 0.4;    ///< [mm] per increment along X, Y, Z; must be > 0
  double angular_deg = 0.2;  ///< [deg] per increment about X, Y, Z; must be > 0
};

/// The 6-vector increment [mm, mm, mm, deg, deg, deg] of one motion: zero except its axis.
Eigen::Matrix<double, 6, 1> increment_of(Motion m, const MotionIncrements& sizes) noexcept;

/// Throws ParameterError unless both sizes are finite and > 0.
void validate(const MotionIncrements& sizes);

}  // namespace rac::nnc
