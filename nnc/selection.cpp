#include "nnc/selection.hpp"

#include <cmath>
#include <string>

#include "nnc/errors.hpp"

namespace rac::nnc {

void validate(const SelectionRules& rules) {
  if (!(rules.learn_factor > 0 && rules.learn_factor <= 1)) {
    throw ParameterError("selection learn_factor must be in (0, 1], got " +
                         std::to_string(rules.learn_factor));
  }
  if (!(std::isfinite(rules.force_limit) && rules.force_limit > 0)) {
    throw ParameterError("selection force_limit must be a finite value > 0, got " +
                         std::to_string(rules.force_limit));
  }
}

Selection select_pattern_motion(const Wrench& before, Motion motion, const Wrench& after,
                                bool free_space, const SelectionRules& rules) noexcept {
  Selection s;
  s.f_before = wrench_magnitude(before);
  s.f_after = wrench_magnitude(after);
  auto decide = [&s](Decision d, DecisionReason r) {
    s.decision = d;
    s.reason = r;
    return s;
  };
  if (!std::isfinite(s.f_before) || !std::isfinite(s.f_after)) {
    return decide(Decision::kErrorRecovery, DecisionReason::kInvalidWrench);
  }
  if (rules.limit_applies_before && s.f_before >= rules.force_limit) {
    return decide(Decision::kErrorRecovery, DecisionReason::kForceLimitBefore);
  }
  if (s.f_after >= rules.force_limit) {
    return decide(Decision::kErrorRecovery, DecisionReason::kForceLimitAfter);
  }
  if (!(s.f_after < rules.learn_factor * s.f_before)) {
    return decide(Decision::kRecall, DecisionReason::kInsufficientDrop);
  }
  if (rules.reject_insertion_axis && is_along_insertion_axis(motion)) {
    return decide(Decision::kRecall, DecisionReason::kInsertionAxisMotion);
  }
  if (rules.reject_free_space && free_space) {
    return decide(Decision::kRecall, DecisionReason::kFreeSpaceStep);
  }
  return decide(Decision::kLearn, DecisionReason::kForceDropped);
}

std::string_view to_string(Decision d) noexcept {
  switch (d) {
    case Decision::kLearn:
      return "learn";
    case Decision::kRecall:
      return "recall";
    case Decision::kErrorRecovery:
      return "error-recovery";
  }
  return "unknown";
}

std::string_view to_string(DecisionReason r) noexcept {
  switch (r) {
    case DecisionReason::kForceDropped:
      return "force dropped below learn_factor x F_before";
    case DecisionReason::kInsufficientDrop:
      return "force did not drop below learn_factor x F_before";
    case DecisionReason::kInsertionAxisMotion:
      return "motion along the insertion axis is never learnt";
    case DecisionReason::kFreeSpaceStep:
      return "steps in free space are never learnt";
    case DecisionReason::kForceLimitBefore:
      return "F before the motion reached the force limit";
    case DecisionReason::kForceLimitAfter:
      return "F after the motion reached the force limit";
    case DecisionReason::kInvalidWrench:
      return "a wrench holds NaN or infinity";
  }
  return "unknown";
}

}  // namespace rac::nnc
