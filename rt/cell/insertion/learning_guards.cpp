#include "rt/cell/insertion/learning_guards.hpp"

#include <cmath>

#include "rt/cell/insertion/contact_cues.hpp"

namespace rac::cell {
namespace {

constexpr double kLiftMm = 0.05;  // a rise of the tip beyond encoder noise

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
