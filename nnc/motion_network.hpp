#pragma once
// The cell's Fuzzy ARTMAP: ART_a takes the 6 scaled F/T values, ART_b the motion as a one-hot
// vector over kAllMotions (both complement coded inside the network). With ρ_b = 0.9 two
// motions match at 10/12 < ρ_b, so every motion is its own ART_b category; with a lower ρ_b
// motions may share one, and the category then stands for the first motion that created it.
//
// Capacity is fixed at construction; train(), predict() and rebuild() never allocate or
// throw. Not thread-safe: one thread owns it.
#include <array>
#include <optional>
#include <span>

#include "nnc/fuzzy_artmap.hpp"
#include "nnc/knowledge_base.hpp"

namespace rac::nnc {

struct MotionAnswer {
  std::optional<Motion> motion;  ///< nullopt: no committed category meets ρ̄_a (or no label)
  Eigen::Index category = -1;    ///< 0-based ART_a category that answered, or -1
};

/// What one rebuild of the network did.
struct RebuildReport {
  Eigen::Index pairs = 0;       ///< pairs presented per epoch
  Eigen::Index categories = 0;  ///< ART_a categories afterwards
  Eigen::Index not_learnt = 0;  ///< presentations that were not learnt (shutdown, full)
  bool converged = false;       ///< the last epoch changed nothing
};

class MotionNetwork {
 public:
  /// @param categories ART_a capacity (> 0). @throw ParameterError on invalid parameters.
  MotionNetwork(const FamParams& params, Eigen::Index categories);

  /// Presents one pair once. Real-time safe.
  TrainResult train(const Pattern& pattern, Motion motion) noexcept;
  /// Clears the network and presents `pairs` in order, params.epochs times.
  RebuildReport rebuild(std::span<const KbPair> pairs) noexcept;
  /// Predicts the motion for a scaled pattern. Real-time safe.
  [[nodiscard]] MotionAnswer predict(const Pattern& pattern) noexcept;

  /// The motion ART_b category `category_b` stands for, if any.
  [[nodiscard]] std::optional<Motion> motion_of(Eigen::Index category_b) const noexcept;
  [[nodiscard]] const FuzzyArtmap& artmap() const noexcept { return artmap_; }
  [[nodiscard]] Eigen::Index categories() const noexcept { return artmap_.art_a().committed(); }

 private:
  FuzzyArtmap artmap_;
  Eigen::VectorXd motion_code_;                                 // one-hot over kAllMotions
  std::array<std::int8_t, kMotionCount> motion_of_category_{};  // -1 = none
};

}  // namespace rac::nnc
