#include "nnc/motion_network.hpp"

namespace rac::nnc {
namespace {
constexpr auto kMotions = static_cast<Eigen::Index>(kMotionCount);
}  // namespace

MotionNetwork::MotionNetwork(const FamParams& params, Eigen::Index categories)
    : artmap_(6, kMotions, categories, kMotions, params),
      motion_code_(Eigen::VectorXd::Zero(kMotions)) {
  motion_of_category_.fill(-1);
}

TrainResult MotionNetwork::train(const Pattern& pattern, Motion motion) noexcept {
  motion_code_.setZero();
  motion_code_[static_cast<Eigen::Index>(index_of(motion))] = 1.0;
  const TrainResult r = artmap_.train_one(pattern, motion_code_);
  if (r.category_b >= 0 && r.category_b < kMotions) {
    auto& slot = motion_of_category_[static_cast<std::size_t>(r.category_b)];
    if (slot < 0) slot = static_cast<std::int8_t>(index_of(motion));
  }
  return r;
}

RebuildReport MotionNetwork::rebuild(std::span<const KbPair> pairs) noexcept {
  artmap_.clear();
  motion_of_category_.fill(-1);
  RebuildReport report;
  report.pairs = static_cast<Eigen::Index>(pairs.size());
  for (int epoch = 0; epoch < artmap_.params().epochs; ++epoch) {
    bool changed = false;
    for (const KbPair& pair : pairs) {
      const TrainResult r = train(pair.pattern, pair.motion);
      changed = changed || !r.stable();
      if (r.status != TrainStatus::kResonated && r.status != TrainStatus::kNewCategory) {
        ++report.not_learnt;
      }
    }
    report.converged = !changed;
  }
  report.categories = categories();
  return report;
}

MotionAnswer MotionNetwork::predict(const Pattern& pattern) noexcept {
  const Prediction p = artmap_.predict(pattern);
  MotionAnswer out;
  out.category = p.category_a;
  if (p.ok()) out.motion = motion_of(p.category_b);
  return out;
}

std::optional<Motion> MotionNetwork::motion_of(Eigen::Index category_b) const noexcept {
  if (category_b < 0 || category_b >= kMotions) return std::nullopt;
  const std::int8_t m = motion_of_category_[static_cast<std::size_t>(category_b)];
  if (m < 0) return std::nullopt;
  return static_cast<Motion>(m);
}

}  // namespace rac::nnc
