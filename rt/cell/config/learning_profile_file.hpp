#pragma once
// A learning profile file (config/profiles/<name>.toml): the NNC's rules and parameters plus
// the cell-level guards and the exploration stage. `original.toml` holds the original cell's
// rules verbatim with every guard off; `rac.toml` is ours, each change documented there with
// the figure that justified it.
//
//   [network]    alpha beta rho_a rho_ab rho_b epsilon epochs         (Fuzzy ARTMAP)
//   [selection]  learn_factor force_limit reject_insertion_axis reject_free_space
//   retrain = "full" | "incremental"
//   [increments] linear_mm angular_deg
//   [guards]     free_space_rule reject_contact_loss reject_lift min_f_before_lb
//                consistent_direction prune_duplicates_distance reflex_when_unsure
//                lateral_before_lift lateral_after_lift twist_after_lift reject_reversal
//                act_with_the_cue
//   [exploration] enabled pitch_mm step_mm max_radius_mm contact_force_lb
//   [insertion]  oscillation_steps free_space_lb   (optional: override rac.toml's [insertion])
#include <filesystem>
#include <optional>
#include <string>

#include "nnc/learning_profile.hpp"
#include "nnc/motion.hpp"
#include "rt/cell/config/toml_reader.hpp"

namespace rac::cell {

/// Guards the original did not have (all off in `original`).
struct LearningGuards {
  bool free_space_rule = false;       // in free space descend (Z-) by rule, not by the network
  bool reject_contact_loss = false;   // no credit when the force fell because contact was lost
  bool reject_lift = false;           // no credit when the step lifted the tip (X/Y leak into Z)
  double min_f_before_lb = 0;         // no credit unless F_before is at least this (noise floor)
  bool consistent_direction = false;  // learn a lateral move only if it is away from the push
  double prune_duplicates_distance =
      0;                          // skip a pair this close (L1, scaled) to one with the same motion
  bool twist_after_lift = false;  // likewise Rz toward relieving mz when the contact twists
                                  // the peg (a square peg turned against its hole)
  bool act_with_the_cue = false;  // a predicted lateral move into the push becomes the move
                                  // away from it (learnt categories recalled across the axis)
  bool reject_reversal = false;   // no credit for a lateral move undoing the last one on its axis
  bool reflex_when_unsure = false;  // no prediction (no category meets rho_a): relieve the dominant
                                    // component, the rule the PKB itself was formed by
  bool lateral_before_lift = false;  // a predicted Z+ while a lateral push is felt (a chamfer or a
                                     // rim) becomes the lateral motion away from it: lifting would
                                     // only start the Z+/Z- cycle of a flat face
  bool lateral_after_lift = false;   // the same lateral motion, but only once a lift from such a
                                     // contact came back to it (the Z+/Z- cycle has begun): the
                                     // network's own answer is tried first, so a learnt lateral
                                     // pair saves the lift and the way back down
};

/// Stage 3: search the face under force control until a chamfer or rim cue appears.
struct ExplorationConfig {
  bool enabled = false;
  double pitch_mm = 1.0;          // spiral pitch (distance between turns)
  double step_mm = 0.4;           // arc length per step (one increment)
  double max_radius_mm = 8.0;     // give up beyond this
  double contact_force_lb = 3.0;  // hold fz near this while searching
  double cue_lateral_lb = 1.0;    // a lateral force above this (and above cue_ratio · fz) is a cue
  double cue_ratio = 0.5;         // lateral/fz above this is a cue (sliding friction on the face
                                  // alone gives about mu = 0.3)
};

/// The stop criterion and free-space threshold a profile sets for itself; absent keys keep
/// rac.toml's [insertion] values. `original` needs its own: the thesis's operator stopped a run
/// only after 105 and 191 motions, so its oscillation window may be no tighter than that.
struct ProfileInsertion {
  int oscillation_steps = 0;  // 0: rac.toml's
  double free_space_lb = -1;  // < 0: rac.toml's
  /// Absent: rac.toml's [sensor] adaptive_settle. `original` keeps the thesis's fixed wait:
  /// its taught knowledge base was read after a fixed settle, and its high-vigilance network
  /// is sensitive to the ~0.05 lb an adaptive read may differ by (15/16 -> 12/16, issue #12).
  std::optional<bool> adaptive_settle;
};

struct CellProfile {
  std::string name;
  nnc::LearningProfile learning;
  nnc::MotionIncrements increments;
  LearningGuards guards;
  ExplorationConfig exploration;
  ProfileInsertion insertion;
};

struct InsertionConfig;
struct SensorConfig;
/// rac.toml's insertion settings with the profile's own [insertion] values applied.
InsertionConfig with_profile(InsertionConfig insertion, const CellProfile& profile);
/// rac.toml's sensor settings with the profile's settle mode applied.
SensorConfig with_profile(SensorConfig sensor, const CellProfile& profile);

/// Reads config/profiles/<name>.toml (or a path). @throw ConfigError with key and reason.
CellProfile load_profile(const std::filesystem::path& file);
/// The file of a profile name in a config dir: <dir>/profiles/<name>.toml.
std::filesystem::path profile_path(const std::filesystem::path& config_dir,
                                   const std::string& name);

}  // namespace rac::cell
