#pragma once
// Fuzzy ARTMAP (Carpenter, Grossberg, Markuzon, Reynolds & Rosen 1992): two Fuzzy ART
// modules, ART_a (inputs a) and ART_b (inputs b), joined by a map field.
//
// Training one pair (a, b), both in [0, 1] and complement coded here:
//  1. ART_b learns b with its own vigilance ρ_b; its resonating node is the label K.
//  2. ART_a searches with ρ_a = ρ̄_a (the baseline, restored for every new input). For each
//     candidate J in choice order (the uncommitted node takes part, T_u = M / (α + 2M)):
//     - uncommitted: commit it (w = I) and map it to K;
//     - |I ∧ w_J| / |I| < ρ_a: reset J, go on;
//     - map-field match |y_b ∧ w_ab_J| / |y_b| >= ρ_ab: resonance, learn w_J, w_ab_J ∧= y_b;
//     - otherwise match tracking: ρ_a = |I ∧ w_J| / |I| + ε, reset J; if ρ_a > 1 the input is
//       not learnt in this presentation (the paper's F2 shutdown).
//  With fast map-field learning every map-field weight vector is either one ART_b node
//  (one-hot) or all zero, so it is stored as one label per ART_a node (kNoLabel = all zero,
//  which can only happen with ρ_ab = 0).
// Prediction: among committed ART_a nodes with match >= ρ̄_a, the highest T_j (lowest index
// on ties) gives its map-field label; none (or an all-zero map) means "no prediction". The
// uncommitted node never predicts.
//
// Capacity of both modules is fixed at construction; train_one(), predict() and train_epoch()
// never allocate, block or throw. Not thread-safe: one thread owns a network.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "nnc/fuzzy_art.hpp"
#include "nnc/input_check.hpp"

namespace rac::nnc {

/// Upper bound on epochs: the category capacity a full retrain needs grows with it.
inline constexpr int kMaxEpochs = 1000;

/// Network parameters. Defaults are the cell's (BRIEF, "The NNC").
struct FamParams {
  double alpha = 0.001;    ///< choice parameter α, > 0
  double beta = 1.0;       ///< learning rate β in (0, 1]; 1 = fast learning
  double rho_a = 0.2;      ///< baseline vigilance ρ̄_a of ART_a, [0, 1]
  double rho_ab = 0.7;     ///< map-field vigilance ρ_ab, [0, 1]
  double rho_b = 0.9;      ///< vigilance ρ_b of ART_b, [0, 1]
  double epsilon = 0.001;  ///< match-tracking increment ε, [0, 1]
  int epochs = 2;  ///< presentations of the whole training set per (re)training, 1..kMaxEpochs
};

/// @throw ParameterError naming the parameter, its value and its range.
void validate(const FamParams& params);

enum class TrainStatus : std::uint8_t {
  kResonated = 0,     ///< an existing ART_a node learnt the pair
  kNewCategory = 1,   ///< a new ART_a node was committed for the pair
  kShutdown = 2,      ///< match tracking lifted ρ_a above 1: not learnt this time
  kCapacityFull = 3,  ///< no node left in ART_a or ART_b: not learnt
  kInvalidInput = 4,  ///< a or b failed validation (see check); nothing changed
};

struct TrainResult {
  TrainStatus status = TrainStatus::kInvalidInput;
  Eigen::Index category_a = -1;  ///< 0-based ART_a node that learnt the pair, or -1
  Eigen::Index category_b = -1;  ///< 0-based ART_b node (the label), or -1
  bool changed = false;          ///< any weight (ART_a, ART_b or map field) changed
  int mismatches = 0;            ///< match-tracking resets during this presentation
  InputCheck check;              ///< the failed check when status == kInvalidInput
  /// The pair was already known exactly: resonated at once, nothing changed.
  [[nodiscard]] bool stable() const noexcept {
    return status == TrainStatus::kResonated && !changed && mismatches == 0;
  }
};

enum class PredictStatus : std::uint8_t { kPredicted = 0, kNoPrediction = 1, kInvalidInput = 2 };

struct Prediction {
  PredictStatus status = PredictStatus::kNoPrediction;
  Eigen::Index category_a = -1;  ///< winning ART_a node (also set when its map is empty)
  Eigen::Index category_b = -1;  ///< predicted ART_b node (the label), -1 without prediction
  InputCheck check;
  [[nodiscard]] bool ok() const noexcept { return status == PredictStatus::kPredicted; }
};

/// What one pass over a training set did.
struct EpochReport {
  Eigen::Index presented = 0;
  Eigen::Index new_categories = 0;
  Eigen::Index mismatches = 0;      ///< match-tracking resets
  Eigen::Index not_learnt = 0;      ///< shutdown, capacity full or invalid input
  Eigen::Index first_failure = -1;  ///< 0-based column of the first invalid input, or -1
  bool changed = false;             ///< something changed; false = converged (every pair stable())
};

class FuzzyArtmap {
 public:
  static constexpr Eigen::Index kNoLabel = -1;

  /// @param features_a, features_b input sizes before complement coding (> 0)
  /// @param capacity_a, capacity_b node counts of ART_a and ART_b (> 0)
  /// @throw ParameterError on any parameter out of range. Allocates everything here.
  FuzzyArtmap(Eigen::Index features_a, Eigen::Index features_b, Eigen::Index capacity_a,
              Eigen::Index capacity_b, const FamParams& params);

  /// Learns one pair (see the file comment). Real-time safe; never throws.
  [[nodiscard]] TrainResult train_one(const Eigen::Ref<const Eigen::VectorXd>& a,
                                      const Eigen::Ref<const Eigen::VectorXd>& b) noexcept;

  /// One pass over column-per-sample sets a (features_a x N) and b (features_b x N), in column
  /// order. Never allocates. Invalid columns are counted in not_learnt and skipped.
  EpochReport train_epoch(const Eigen::Ref<const Eigen::MatrixXd>& a,
                          const Eigen::Ref<const Eigen::MatrixXd>& b) noexcept;

  /// Predicts the label of a (see the file comment). Real-time safe; never throws.
  [[nodiscard]] Prediction predict(const Eigen::Ref<const Eigen::VectorXd>& a) noexcept;

  /// Forgets everything (all nodes uncommitted). No allocation.
  void clear() noexcept;

  [[nodiscard]] const FamParams& params() const noexcept { return params_; }
  [[nodiscard]] const FuzzyArt& art_a() const noexcept { return art_a_; }
  [[nodiscard]] const FuzzyArt& art_b() const noexcept { return art_b_; }
  /// Map-field label of committed ART_a node j (an ART_b node index, or kNoLabel).
  [[nodiscard]] Eigen::Index label_of(Eigen::Index j) const noexcept {
    return map_[static_cast<std::size_t>(j)];
  }

 private:
  TrainResult search_art_a(Eigen::Index label, TrainResult result) noexcept;

  FamParams params_;
  FuzzyArt art_a_;
  FuzzyArt art_b_;
  std::vector<Eigen::Index> map_;  // per ART_a node: its ART_b label
  Eigen::VectorXd coded_a_;        // complement-coded input buffers (preallocated)
  Eigen::VectorXd coded_b_;
};

}  // namespace rac::nnc
