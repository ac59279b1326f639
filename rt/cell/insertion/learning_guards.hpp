#pragma once
// The learning guards of a profile (the original has none): reasons not to credit a motion
// with the force drop that followed it, even when the selection rule says "learn".
//  - contact loss: the force fell because the peg left the surface, not because the motion
//    relieved it (F_after below the free-space threshold);
//  - lift: the step raised the tip (X/Y steps leak 28-64% into Z on the PUMA), which is
//    contact loss in disguise;
//  - noise floor: F_before too small for a 10% drop to mean anything;
//  - direction: a lateral motion that does not move away from the push (force) or toward the
//    hole (rim moment) cannot be what relieved the contact;
//  - duplicates: the pattern is already known with the same motion;
//  - reversal: a lateral move that undoes the last lateral move on its axis corrects our own
//    overshoot across the hole's axis; the pattern says nothing about which side the hole is
//    on, so learning it would give the X+/X- limit cycles of learnt pairs crossing the axis.
#include <optional>
#include <string>

#include "nnc/knowledge_base.hpp"
#include "nnc/motion.hpp"
#include "rt/cell/config/learning_profile_file.hpp"
#include "rt/cell/config/rac_config.hpp"
#include "rt/cell/insertion/cell_ports.hpp"

namespace rac::cell {

struct GuardVerdict {
  bool allows = true;
  std::string reason;  // why not, when !allows
};

GuardVerdict check_guards(const LearningGuards& guards, const InsertionConfig& insertion,
                          const SteadyReading& before, nnc::Motion motion,
                          const SteadyReading& after, const Pose& pose_before,
                          const Pose& pose_after, const nnc::KnowledgeBase& kb,
                          std::optional<nnc::Motion> previous_lateral = std::nullopt);

}  // namespace rac::cell
