#pragma once
// What a steady contact wrench says about where the obstacle, or the hole, is: the one place
// for the lateral cues that the exploration stage, the lateral trial of the insertion loop and
// the learning guards' direction check read.
//
// Sign convention: the wrench is what the environment exerts on the peg about its tip. A wall
// (or a chamfer) on the -X side pushes with fx > 0: the motion away from it is X+. Resting on
// the rim with the support on the -X side of the tip gives my = -x_c·fz > 0: the hole is at +X.
// Likewise fy > 0 or mx < 0 point to Y+.
#include <optional>

#include "nnc/motion.hpp"
#include "rt/cell/insertion/cell_ports.hpp"

namespace rac::cell {

/// Is there a lateral cue at all (the exploration stage hands over to the NNC when there is):
/// a lateral force above `min_lateral_lb` and above `min_ratio`·fz, or a moment above twice
/// `min_lateral_lb` (only an edge or a corner touching - a rim or a chamfer - gives moments).
[[nodiscard]] bool has_lateral_cue(const Wrench& w, double min_lateral_lb, double min_ratio);

/// A lateral push (chamfer, rim, wall) felt while pressing: the X or Y motion away from its
/// larger component, or nullopt when the push is too weak to tell from sliding friction.
[[nodiscard]] std::optional<nnc::Motion> lateral_relief(const Wrench& w);

/// A twist felt while pressing (a square peg's corners on the chamfer of a hole turned against
/// it): Rz toward relieving mz, when |mz| is at least 1 lb·in and at least half the lateral push
/// (a round peg's friction gives a few tenths of a lb·in at most). Else nullopt.
[[nodiscard]] std::optional<nnc::Motion> twist_relief(const Wrench& w);

/// Does this motion move away from the push (force) or toward the hole a rim moment points to?
/// Z motions and rotations have no lateral direction to check: always true.
[[nodiscard]] bool moves_with_the_cue(nnc::Motion motion, const Wrench& w);

}  // namespace rac::cell
