#pragma once
// NncController: the per-insertion NNC object the rest of the cell calls.
//
// One per cell (it lives across insertions and owns the knowledge base and the network):
//   begin_insertion(n, state)  applies the learning state (START drops learnt pairs; OFF
//                              builds the network from the PKB only) and rebuilds the network
//   predict(steady wrench)     -> a motion, or none (the NNC cannot tell: the caller decides)
//   observe(before, motion, after, free_space)
//                              -> the pattern-motion selection (learn / recall / error, with
//                                 its reason); on "learn" while the state learns, the pair
//                                 (scaled wrench before, motion) joins the EKB and the network
//                                 is retrained (full rebuild or incremental, per profile)
//   stats()                    new patterns, decisions, timing of predict and retrain
//
// Wrenches are rac::nnc::Wrench [lb, lb·in] in the project's sign convention (wrench.hpp).
// Motions map to ART_b categories through the one-hot code of kAllMotions, complement coded.
//
// Thread rules: not thread-safe; the NNC worker thread owns it. After construction nothing
// allocates, locks or throws: begin_insertion, predict and observe are bounded by the
// capacities in the LearningProfile (a test counts allocations). Time is read through the
// rac::rt::Clock given at construction (a real clock: processing times are CPU work).
// knowledge_base() may be saved (kb_file.hpp) by the owning thread, e.g. between insertions;
// another thread must not read it while the worker may call observe().
// Budget (bench/nnc, 2-core 2.1 GHz host, CPU time): predict ~0.04 us with 12 categories and
// ~3 us with 1000; a full rebuild of a 100-pair KB (2 epochs) ~70 us; all far inside the
// 28 ms ALTER cycle.
#include <array>
#include <cstdint>

#include "nnc/ft_scaling.hpp"
#include "nnc/fuzzy_artmap.hpp"
#include "nnc/knowledge_base.hpp"
#include "nnc/learning_profile.hpp"
#include "nnc/learning_state.hpp"
#include "nnc/motion_network.hpp"
#include "nnc/selection.hpp"
#include "rt/core/clock.hpp"

namespace rac::nnc {

/// Count, last, maximum and total duration of one kind of work [ns].
struct TimingStats {
  std::uint64_t count = 0;
  rt::Nanos last_ns = 0;
  rt::Nanos max_ns = 0;
  rt::Nanos total_ns = 0;
  void record(rt::Nanos ns) noexcept;
};

struct NncStats {
  std::uint32_t insertion = 0;           ///< current insertion number
  std::uint32_t steps = 0;               ///< observe() calls this insertion
  std::uint32_t new_patterns = 0;        ///< pairs learnt this insertion
  std::uint64_t total_new_patterns = 0;  ///< pairs learnt since construction
  std::uint32_t learn_decisions = 0;     ///< this insertion, whether or not the state learnt
  std::uint32_t recall_decisions = 0;
  std::uint32_t error_decisions = 0;
  std::uint32_t no_predictions = 0;  ///< predict() calls that gave no motion, this insertion
  rt::Nanos processing_ns = 0;       ///< predict + retrain time this insertion
  TimingStats predict;               ///< since construction
  TimingStats retrain;               ///< since construction (full or incremental)
};

/// Why predict() gave no motion.
enum class NoMotionReason : std::uint8_t {
  kNone = 0,           ///< a motion was predicted
  kInvalidWrench = 1,  ///< NaN/inf in the wrench
  kNoCategory = 2,     ///< no committed category meets ρ̄_a (or its map field is empty)
};

struct MotionPrediction {
  std::optional<Motion> motion;
  NoMotionReason reason = NoMotionReason::kNoCategory;
  Eigen::Index category = -1;     ///< 0-based ART_a category that answered, or -1
  std::uint8_t clamped_mask = 0;  ///< axes of the wrench beyond full scale (see ft_scaling.hpp)
};

/// Why a "learn" decision did not add a pair.
enum class LearnSkip : std::uint8_t {
  kNone = 0,               ///< learnt (or the decision was not "learn")
  kStateInhibits = 1,      ///< learning state OFF or STOP
  kKnowledgeBaseFull = 2,  ///< capacity reached
  kNetworkRejected = 3,    ///< incremental mode: the pair is in the EKB but the network's
                           ///< train_one did not learn it (shutdown/full); a rebuild will
};

struct StepOutcome {
  Selection selection;  ///< the decision, its reason, F before and after
  bool learnt = false;  ///< the pair joined the EKB and the network was retrained
  LearnSkip skip = LearnSkip::kNone;
  std::uint8_t clamped_mask = 0;  ///< axes of `before` clamped when scaled
};

class NncController {
 public:
  /// @param kb the knowledge base to start from (PKB, possibly with learnt pairs); its scaling
  ///        and parameters are replaced by `scaling` and profile.network.
  /// @throw ParameterError on an invalid profile or scaling, or if kb holds more pairs than
  ///        profile.kb_capacity. Allocates everything here, then trains the network (state ON).
  NncController(const LearningProfile& profile, const FtScaling& scaling, const KnowledgeBase& kb,
                const rt::Clock& clock = rt::real_clock());

  /// Starts insertion `insertion` in `state` (see learning_state.hpp); resets the per-insertion
  /// statistics and rebuilds the network. No allocation.
  void begin_insertion(std::uint32_t insertion, LearningState state) noexcept;

  /// Predicts the motion for a steady wrench. No allocation, no throw.
  [[nodiscard]] MotionPrediction predict(const Wrench& steady) noexcept;

  /// Judges one step and learns from it when the rules and the state allow. No allocation.
  [[nodiscard]] StepOutcome observe(const Wrench& before, Motion motion, const Wrench& after,
                                    bool free_space) noexcept;

  /// Rebuilds the network from the knowledge base (PKB only in state OFF). No allocation.
  RebuildReport rebuild() noexcept;

  [[nodiscard]] const KnowledgeBase& knowledge_base() const noexcept { return kb_; }
  [[nodiscard]] const MotionNetwork& network() const noexcept { return network_; }
  [[nodiscard]] const NncStats& stats() const noexcept { return stats_; }
  [[nodiscard]] LearningState state() const noexcept { return state_; }
  [[nodiscard]] const LearningProfile& profile() const noexcept { return profile_; }
  [[nodiscard]] const RebuildReport& last_rebuild() const noexcept { return last_rebuild_; }
  /// Predicts for an already scaled pattern, without touching the statistics.
  [[nodiscard]] MotionAnswer classify(const Pattern& pattern) noexcept {
    return network_.predict(pattern);
  }

 private:
  bool retrain_after(const KbPair& pair) noexcept;

  LearningProfile profile_;
  FtScaling scaling_;
  const rt::Clock& clock_;
  KnowledgeBase kb_;
  MotionNetwork network_;
  LearningState state_ = LearningState::kOn;
  NncStats stats_;
  RebuildReport last_rebuild_;
};

}  // namespace rac::nnc
