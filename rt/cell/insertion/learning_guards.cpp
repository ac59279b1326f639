#include "rt/cell/insertion/learning_guards.hpp"

#include <cmath>

namespace rac::cell {
namespace {

constexpr double kLiftMm = 0.05;      // a rise of the tip beyond encoder noise
constexpr double kDirectionLb = 0.3;  // a component this large has a meaningful sign

// Does a lateral motion move away from the push, or toward the hole a rim moment points to?
// Sign convention: the wrench is what the environment exerts on the peg about its tip. A wall
// on the -X side pushes with fx > 0 (move X+); resting on the rim with the support on the -X
// side of the tip gives my = -x_c·fz > 0 (the hole is at +X: move X+); likewise fy > 0 or
// mx < 0 point to Y+.
bool moves_with_the_cue(nnc::Motion motion, const Wrench& w) {
  const int axis = nnc::axis_of(motion);
  const int sign = nnc::sign_of(motion);
  if (axis > 1) return true;  // Z and rotations: no lateral direction to check
  const double force = axis == 0 ? w[0] : w[1];
  const double moment = axis == 0 ? w[4] : -w[3];
  return (std::fabs(force) > kDirectionLb && force * sign > 0) ||
         (std::fabs(moment) > kDirectionLb && moment * sign > 0);
}

bool duplicate(const nnc::KnowledgeBase& kb, const Wrench& before, nnc::Motion motion,
               double distance) {
  const auto scaled = kb.scaling().scale(before);
  for (const auto& pair : kb.pairs()) {
    if (pair.motion == motion && (pair.pattern - scaled.values).cwiseAbs().sum() < distance)
      return true;
  }
  return false;
}

bool reverses(nnc::Motion motion, std::optional<nnc::Motion> previous) {
  return previous && nnc::axis_of(motion) == nnc::axis_of(*previous) &&
         nnc::sign_of(motion) != nnc::sign_of(*previous);
}

}  // namespace

GuardVerdict check_guards(const LearningGuards& g, const InsertionConfig& insertion,
                          const SteadyReading& before, nnc::Motion motion,
                          const SteadyReading& after, const Pose& pose_before,
                          const Pose& pose_after, const nnc::KnowledgeBase& kb,
                          std::optional<nnc::Motion> previous_lateral) {
  if (g.reject_contact_loss && after.wrench.norm() < insertion.free_space_lb) {
    return {false, "guard: contact lost, not relieved"};
  }
  if (g.reject_lift && nnc::is_linear(motion) && !nnc::is_along_insertion_axis(motion) &&
      pose_after[2] - pose_before[2] > kLiftMm) {
    return {false, "guard: the step lifted the tip"};
  }
  if (g.min_f_before_lb > 0 && before.wrench.norm() < g.min_f_before_lb) {
    return {false, "guard: F_before below the noise floor"};
  }
  if (g.consistent_direction && !moves_with_the_cue(motion, before.wrench)) {
    return {false, "guard: motion not away from the contact"};
  }
  if (g.reject_reversal && reverses(motion, previous_lateral)) {
    return {false, "guard: reverses the last lateral move (crossed the axis)"};
  }
  if (g.prune_duplicates_distance > 0 &&
      duplicate(kb, before.wrench, motion, g.prune_duplicates_distance)) {
    return {false, "guard: duplicate of a known pair"};
  }
  return {};
}

}  // namespace rac::cell
