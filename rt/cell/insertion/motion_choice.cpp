#include "rt/cell/insertion/motion_choice.hpp"

#include <array>
#include <cmath>

#include "rt/cell/insertion/contact_cues.hpp"

namespace rac::cell {
namespace {
constexpr std::array<std::string_view, 8> kSourceNames = {"explore", "rule", "nnc",    "twist",
                                                          "lateral", "away", "reflex", "default"};
static_assert(kSourceNames.size() == static_cast<std::size_t>(MotionSource::kDefault) + 1);
}  // namespace

std::string_view to_string(MotionSource source) noexcept {
  return kSourceNames[static_cast<std::size_t>(source)];
}

nnc::Motion reflex_motion(const Wrench& w, const nnc::FtScaling& scaling) {
  int axis = 0;
  double best = -1;
  for (int i = 0; i < 6; ++i) {
    const double v = std::fabs(w[i]) / scaling.full_scale[static_cast<std::size_t>(i)];
    if (v > best) {
      best = v;
      axis = i;
    }
  }
  return nnc::motion_for(axis, w[axis] >= 0 ? +1 : -1);
}

MotionChooser::MotionChooser(const LearningGuards& guards, const ExplorationConfig& exploration,
                             const nnc::MotionIncrements& increments)
    : guards_(guards), explorer_(exploration, increments) {}

MotionChoice MotionChooser::choose(nnc::NncController& nnc, const Wrench& before, bool free_space) {
  if (auto m = explorer_.next(before, free_space)) return {m, MotionSource::kExplore, false};
  if (free_space && guards_.free_space_rule) {
    return {nnc::kInsertionMotion, MotionSource::kRule, false};
  }
  MotionChoice choice =
      guarded(nnc.predict(before), before, free_space, nnc.knowledge_base().scaling());
  choice.predicted = true;
  return choice;
}

MotionChoice MotionChooser::guarded(const nnc::MotionPrediction& prediction, const Wrench& before,
                                    bool free_space, const nnc::FtScaling& scaling) const {
  const bool lateral_now =
      guards_.lateral_before_lift || (guards_.lateral_after_lift && lifted_recently());
  if (prediction.motion && *prediction.motion == nnc::Motion::kZPlus && lateral_now) {
    if (auto twist = twist_relief(before); twist && guards_.twist_after_lift && lifted_recently()) {
      return {twist, MotionSource::kTwist};
    }
    if (auto lateral = lateral_relief(before)) return {lateral, MotionSource::kLateral};
  }
  if (prediction.motion && guards_.act_with_the_cue &&
      !moves_with_the_cue(*prediction.motion, before)) {
    // A learnt lateral category recalled on the wrong side of the hole's axis: moving into
    // the push is never a relief. Move away from the larger push instead.
    if (auto relief = lateral_relief(before)) return {relief, MotionSource::kAway};
  }
  if (prediction.motion) return {prediction.motion, MotionSource::kNnc};
  if (!free_space && guards_.reflex_when_unsure) {
    return {reflex_motion(before, scaling), MotionSource::kReflex};
  }
  if (free_space) {
    return {nnc::kInsertionMotion, MotionSource::kDefault};  // nothing predicted: keep descending
  }
  return {std::nullopt, MotionSource::kNnc};
}

void MotionChooser::record(nnc::Motion motion, const Wrench& before) {
  ++steps_since_cue_lift_;
  if (motion == nnc::Motion::kZPlus && (lateral_relief(before) || twist_relief(before))) {
    steps_since_cue_lift_ = 0;
  }
  if (!nnc::is_along_insertion_axis(motion)) {
    steps_since_cue_lift_ = kRecentSteps + 1;  // a lateral move or a twist: the cycle is broken
  }
}

}  // namespace rac::cell
