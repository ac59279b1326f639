#include "nnc/controller.hpp"

#include "nnc/errors.hpp"

namespace rac::nnc {
namespace {

Eigen::Index category_capacity(const LearningProfile& p) {
  validate(p);
  if (p.category_capacity > 0) return static_cast<Eigen::Index>(p.category_capacity);
  return static_cast<Eigen::Index>(p.kb_capacity) * p.network.epochs;
}

KnowledgeBase copy_with_capacity(const KnowledgeBase& kb, const LearningProfile& p,
                                 const FtScaling& scaling) {
  if (kb.size() > p.kb_capacity) {
    throw ParameterError("the knowledge base holds " + std::to_string(kb.size()) +
                         " pairs, more than kb_capacity " + std::to_string(p.kb_capacity));
  }
  KnowledgeBase copy(p.kb_capacity);
  copy.set_scaling(scaling);
  copy.set_params(p.network);
  for (const KbPair& pair : kb.pairs()) copy.add(pair);
  return copy;
}

}  // namespace

void TimingStats::record(rt::Nanos ns) noexcept {
  ++count;
  last_ns = ns;
  max_ns = std::max(max_ns, ns);
  total_ns += ns;
}

NncController::NncController(const LearningProfile& profile, const FtScaling& scaling,
                             const KnowledgeBase& kb, const rt::Clock& clock)
    : profile_(profile),
      scaling_(scaling),
      clock_(clock),
      kb_(copy_with_capacity(kb, profile, scaling)),
      network_(profile.network, category_capacity(profile)) {
  begin_insertion(0, LearningState::kOn);
}

void NncController::begin_insertion(std::uint32_t insertion, LearningState state) noexcept {
  state_ = state;
  if (state == LearningState::kStart) kb_.drop_learnt();
  const TimingStats predict = stats_.predict;
  const TimingStats retrain = stats_.retrain;
  const std::uint64_t total = stats_.total_new_patterns;
  stats_ = NncStats{};
  stats_.insertion = insertion;
  stats_.predict = predict;
  stats_.retrain = retrain;
  stats_.total_new_patterns = total;
  (void)rebuild();
}

RebuildReport NncController::rebuild() noexcept {
  last_rebuild_ = network_.rebuild(uses_pkb_only(state_) ? kb_.pkb() : kb_.pairs());
  return last_rebuild_;
}

MotionPrediction NncController::predict(const Wrench& steady) noexcept {
  const rt::Nanos start = clock_.now();
  MotionPrediction out;
  const ScaledPattern scaled = scaling_.scale(steady);
  out.clamped_mask = scaled.clamped_mask;
  if (!scaled.finite) {
    out.reason = NoMotionReason::kInvalidWrench;
  } else {
    const MotionAnswer answer = network_.predict(scaled.values);
    out.category = answer.category;
    out.motion = answer.motion;
    out.reason = out.motion ? NoMotionReason::kNone : NoMotionReason::kNoCategory;
  }
  if (!out.motion) ++stats_.no_predictions;
  const rt::Nanos spent = clock_.now() - start;
  stats_.predict.record(spent);
  stats_.processing_ns += spent;
  return out;
}

bool NncController::retrain_after(const KbPair& pair) noexcept {
  const rt::Nanos start = clock_.now();
  bool learnt = true;
  if (profile_.retrain == RetrainMode::kFullRebuild) {
    (void)rebuild();
  } else {
    const TrainResult r = network_.train(pair.pattern, pair.motion);
    learnt = r.status == TrainStatus::kResonated || r.status == TrainStatus::kNewCategory;
  }
  const rt::Nanos spent = clock_.now() - start;
  stats_.retrain.record(spent);
  stats_.processing_ns += spent;
  return learnt;
}

StepOutcome NncController::observe(const Wrench& before, Motion motion, const Wrench& after,
                                   bool free_space) noexcept {
  ++stats_.steps;
  StepOutcome out;
  out.selection = select_pattern_motion(before, motion, after, free_space, profile_.selection);
  switch (out.selection.decision) {
    case Decision::kRecall:
      ++stats_.recall_decisions;
      return out;
    case Decision::kErrorRecovery:
      ++stats_.error_decisions;
      return out;
    case Decision::kLearn:
      ++stats_.learn_decisions;
      break;
  }
  if (!learns(state_)) {
    out.skip = LearnSkip::kStateInhibits;
    return out;
  }
  const ScaledPattern scaled = scaling_.scale(before);
  out.clamped_mask = scaled.clamped_mask;
  if (!kb_.try_add_learnt(scaled.values, motion, stats_.insertion, stats_.steps)) {
    out.skip = LearnSkip::kKnowledgeBaseFull;
    return out;
  }
  ++stats_.new_patterns;
  ++stats_.total_new_patterns;
  out.learnt = retrain_after(kb_.pairs().back());
  if (!out.learnt) out.skip = LearnSkip::kNetworkRejected;
  return out;
}

}  // namespace rac::nnc
