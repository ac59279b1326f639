#pragma once
// Pattern-motion selection: after one increment, decide whether the (pattern before, motion)
// pair is learnt, only recalled, or whether the cell must stop (BRIEF, "The NNC").
//
// With F = ‖(fx, fy, fz, mx, my mz)‖ before and after the motion, the original rules are:
//   F_before >= F_limit or F_after >= F_limit          -> error recovery (stop, alert)
//   F_after < factor · F_before (factor 0.1), motion not along Z, step not in free space
//                                                       -> learn
//   otherwise (0.1·F_before <= F_after < F_limit, or a Z± / free-space pair)
//                                                       -> recall only
// Every decision carries its reason, so reports can say why a pair was or was not learnt.
//
// SelectionRules is the extension point for later learning profiles (extra guards): each rule
// is a plain field the integration can fill from TOML; the defaults are the original rules.
// Thread rules: pure functions, real-time safe (no allocation, no throw).
#include <cstdint>
#include <string_view>

#include "nnc/motion.hpp"
#include "nnc/wrench.hpp"

namespace rac::nnc {

struct SelectionRules {
  double learn_factor = 0.1;          ///< learn when F_after < learn_factor · F_before; (0, 1]
  double force_limit = 15.0;          ///< F_limit, on F [lb and lb·in mixed, as F is]; > 0
  bool reject_insertion_axis = true;  ///< never learn Z+ / Z- pairs (they corrupt the PKB)
  bool reject_free_space = true;      ///< never learn steps made in free space
  bool limit_applies_before = true;   ///< F_before >= F_limit is an error too ("F >= F_limit")
};

/// @throw ParameterError naming the field and its range.
void validate(const SelectionRules& rules);

enum class Decision : std::uint8_t { kLearn = 0, kRecall = 1, kErrorRecovery = 2 };

enum class DecisionReason : std::uint8_t {
  kForceDropped = 0,         ///< learn: F_after < factor · F_before
  kInsufficientDrop = 1,     ///< recall: F_after >= factor · F_before
  kInsertionAxisMotion = 2,  ///< recall: the force dropped, but the motion was Z+ or Z-
  kFreeSpaceStep = 3,        ///< recall: the force dropped, but the step was in free space
  kForceLimitBefore = 4,     ///< error: F_before >= F_limit
  kForceLimitAfter = 5,      ///< error: F_after >= F_limit
  kInvalidWrench = 6,        ///< error: a wrench holds NaN or inf
};

struct Selection {
  Decision decision = Decision::kRecall;
  DecisionReason reason = DecisionReason::kInsufficientDrop;
  double f_before = 0.0;  ///< F before the motion
  double f_after = 0.0;   ///< F after the motion
};

/// Applies the rules (see the file comment) in this order: invalid wrench, force limit,
/// force drop, insertion axis, free space.
[[nodiscard]] Selection select_pattern_motion(const Wrench& before, Motion motion,
                                              const Wrench& after, bool free_space,
                                              const SelectionRules& rules) noexcept;

/// "learn", "recall", "error-recovery".
std::string_view to_string(Decision d) noexcept;
/// A short sentence, e.g. "force dropped below 0.1 x F_before".
std::string_view to_string(DecisionReason r) noexcept;

}  // namespace rac::nnc
