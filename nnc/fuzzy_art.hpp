#pragma once
// One Fuzzy ART module (Carpenter, Grossberg & Rosen 1991; as used inside Fuzzy ARTMAP,
// Carpenter, Grossberg et al. 1992), working on complement-coded inputs I of size 2M.
//
//   choice     T_j = |I ∧ w_j| / (α + |w_j|)             (∧ = element-wise min, |.| = L1 norm)
//   resonance  |I ∧ w_J| / |I| >= ρ
//   learning   w_J <- β (I ∧ w_J) + (1 - β) w_J
// Uncommitted nodes have w = 1 (so T_u = M / (α + 2M), match 1); committing copies the input,
// w = I, whatever β (fast commit, slow recode). Ties go to the lowest index; the uncommitted
// node comes after every committed one, so it loses ties.
//
// The module is a search engine: begin_search() sweeps the choice function once over all
// committed nodes (a column-major weight matrix, one contiguous column per node), then
// next_choice()/reset() walk the nodes in choice order. FuzzyArtmap drives the search with
// match tracking; present() is the plain Fuzzy ART search used for ART_b.
//
// Capacity (the number of nodes) is fixed at construction: nothing allocates afterwards.
// Thread rules: not thread-safe; one thread owns a module. No call after construction
// allocates, blocks or throws.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace rac::nnc {

class FuzzyArt {
 public:
  /// Returned by next_choice() when the uncommitted node wins.
  static constexpr Eigen::Index kUncommitted = -1;
  /// Returned by next_choice() when every node is reset (and no uncommitted node is left).
  static constexpr Eigen::Index kNone = -2;

  /// @param features M, the input size before complement coding (> 0)
  /// @param capacity maximum number of committed nodes (> 0)
  /// @param alpha choice parameter α (> 0), @param beta learning rate β in (0, 1]
  /// @throw ParameterError on a value out of range. Allocates all storage here.
  FuzzyArt(Eigen::Index features, Eigen::Index capacity, double alpha, double beta);

  [[nodiscard]] Eigen::Index features() const noexcept { return features_; }
  [[nodiscard]] Eigen::Index capacity() const noexcept { return weights_.cols(); }
  [[nodiscard]] Eigen::Index committed() const noexcept { return committed_; }
  [[nodiscard]] double alpha() const noexcept { return alpha_; }
  [[nodiscard]] double beta() const noexcept { return beta_; }

  /// Forget every category (back to all nodes uncommitted). No allocation.
  void clear() noexcept { committed_ = 0; }

  /// Weight vector w_j (size 2M) of committed node j.
  [[nodiscard]] auto weights(Eigen::Index j) const noexcept { return weights_.col(j); }
  /// |w_j|, kept up to date on every learning step.
  [[nodiscard]] double weight_norm(Eigen::Index j) const noexcept { return norms_[j]; }

  /// Sweeps |I ∧ w_j| and T_j over the committed nodes and clears every reset flag.
  /// `coded` (size 2M, complement coded, values in [0, 1]) must stay alive and unchanged
  /// until the search ends. Precondition (assert): coded.size() == 2M.
  void begin_search(const Eigen::Ref<const Eigen::VectorXd>& coded) noexcept;

  /// The node that wins the choice among those not yet reset: a committed index, kUncommitted
  /// (its T_u beats every remaining committed node, and a node is free), or kNone.
  /// The first call of a search is one linear scan; a search that goes on (resets) builds a
  /// max-heap of the candidates once, so a long match-tracking search costs O(N + k log N)
  /// for k resets instead of O(k N). Either way the order is the same strict order: higher
  /// T_j first, lower index on ties.
  [[nodiscard]] Eigen::Index next_choice() noexcept;
  /// Removes committed node j from the rest of this search.
  void reset(Eigen::Index j) noexcept { reset_[static_cast<std::size_t>(j)] = 1; }

  /// Choice T_j and match |I ∧ w_j| / |I| of committed node j for the current search.
  [[nodiscard]] double choice(Eigen::Index j) const noexcept { return choice_[j]; }
  [[nodiscard]] double match(Eigen::Index j) const noexcept {
    return overlap_[j] / static_cast<double>(features_);  // |I| = M for coded inputs
  }
  /// T_u = M / (α + 2M), the choice value of an uncommitted node.
  [[nodiscard]] double uncommitted_choice() const noexcept;

  /// Commits the next free node to the current input (w = I). Precondition: a node is free.
  /// @return the new node's index.
  Eigen::Index commit() noexcept;
  /// Learns the current input into committed node j. @return true if any weight changed.
  bool learn(Eigen::Index j) noexcept;

  struct Outcome {
    Eigen::Index node = kNone;  ///< the resonating node, or kNone when the module is full
    bool committed = false;     ///< node was committed by this presentation
    bool changed = false;       ///< weights changed (always true for a commit)
  };
  /// Plain Fuzzy ART presentation with vigilance rho in [0, 1]: search, then commit or learn.
  Outcome present(const Eigen::Ref<const Eigen::VectorXd>& coded, double rho) noexcept;

  /// Prediction helper: the committed node with the highest T_j among those whose match is
  /// >= rho (lowest index on ties), or kNone; one fused sweep, no search state is changed.
  [[nodiscard]] Eigen::Index best_match(const Eigen::Ref<const Eigen::VectorXd>& coded,
                                        double rho) const noexcept;

 private:
  template <int kRows>
  void sweep(const double* input) noexcept;
  template <int kRows>
  [[nodiscard]] Eigen::Index best_match_fixed(const double* input, double rho) const noexcept;
  [[nodiscard]] bool before(Eigen::Index a, Eigen::Index b) const noexcept {
    return choice_[a] > choice_[b] || (choice_[a] == choice_[b] && a < b);
  }

  Eigen::Index features_;
  double alpha_;
  double beta_;
  Eigen::Index committed_ = 0;
  Eigen::MatrixXd weights_;  // 2M x capacity, column j = w_j
  Eigen::VectorXd norms_;    // |w_j|
  Eigen::VectorXd overlap_;  // |I ∧ w_j| of the current search
  Eigen::VectorXd choice_;   // T_j of the current search
  std::vector<std::uint8_t> reset_;
  std::vector<Eigen::Index> heap_;  // candidates of a long search (max-heap by before())
  std::size_t heap_size_ = 0;
  bool scanned_ = false;  // the first (linear) pick of this search was made
  bool heap_built_ = false;
  const double* input_ = nullptr;  // the current search's coded input (2M values)
};

}  // namespace rac::nnc
