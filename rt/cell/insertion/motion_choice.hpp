#pragma once
// Who chooses an insertion step's motion, in this order: the exploration stage (when the
// profile enables it), the free-space rule (guards.free_space_rule), then the network, whose
// answer the profile's choice guards may replace (a lateral move instead of a lift, a twist, the
// move away from the push, the primitive reflex when it has no answer). MotionSource names
// which one decided: the traces, the desk and the step's counts (exploration motions are not
// alignment motions, and never teach) read it.
#include <cstdint>
#include <optional>
#include <string_view>

#include "nnc/controller.hpp"
#include "nnc/motion.hpp"
#include "rt/cell/config/learning_profile_file.hpp"
#include "rt/cell/insertion/cell_ports.hpp"
#include "rt/cell/insertion/exploration.hpp"

namespace rac::cell {

enum class MotionSource : std::uint8_t {
  kExplore,  // "explore": the exploration stage's spiral
  kRule,     // "rule": free space, descend by rule
  kNnc,      // "nnc": the network's prediction
  kTwist,    // "twist": a predicted lift became Rz toward relieving mz
  kLateral,  // "lateral": a predicted lift became the lateral move away from the push
  kAway,     // "away": a predicted lateral move into the push became the move away from it
  kReflex,   // "reflex": no prediction in contact: relieve the dominant component
  kDefault,  // "default": no prediction in free space: keep descending
};

/// "explore", "rule", "nnc", ... as listed above.
[[nodiscard]] std::string_view to_string(MotionSource source) noexcept;

struct MotionChoice {
  /// None: nobody had a motion for this contact pattern.
  std::optional<nnc::Motion> motion = std::nullopt;
  MotionSource source = MotionSource::kNnc;
  bool predicted = false;  // the network was asked (its predict time is the step's to record)
};

/// The primitive reflex: the motion that relieves the dominant component of `w` (relative to
/// the scaling's full scale), in the PKB's sign convention (fx > 0: obstacle on -X, move X+).
[[nodiscard]] nnc::Motion reflex_motion(const Wrench& w, const nnc::FtScaling& scaling);

/// One insertion's motion choice: the exploration stage's search and the memory of recent
/// lifts live across its steps. Not thread-safe; the insertion's thread owns it.
class MotionChooser {
 public:
  MotionChooser(const LearningGuards& guards, const ExplorationConfig& exploration,
                const nnc::MotionIncrements& increments);

  /// The motion for the steady wrench `before` (`free_space`: no contact).
  [[nodiscard]] MotionChoice choose(nnc::NncController& nnc, const Wrench& before, bool free_space);
  /// Records the motion made from `before` (the lift memory's input).
  void record(nnc::Motion motion, const Wrench& before);

 private:
  // Remembers a lift (Z+) made from a contact with a lateral cue, so that coming back down
  // onto the same kind of contact is recognised as the start of a Z+/Z- cycle.
  static constexpr int kRecentSteps = 3;  // the lift, the descent back, and the new contact
  [[nodiscard]] bool lifted_recently() const { return steps_since_cue_lift_ <= kRecentSteps; }
  [[nodiscard]] MotionChoice guarded(const nnc::MotionPrediction& prediction, const Wrench& before,
                                     bool free_space, const nnc::FtScaling& scaling) const;

  LearningGuards guards_;
  Explorer explorer_;
  int steps_since_cue_lift_ = kRecentSteps + 1;
};

}  // namespace rac::cell
