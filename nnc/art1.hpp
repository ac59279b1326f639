#pragma once
// ART-1 with fast learning (Carpenter & Grossberg 1987), for binary inputs I in {0,1}^M.
//
//   bottom-up weights  b_j = L · z_j / (L - 1 + |z_j|)   (z_j the top-down template, L > 1)
//   choice             T_j = b_j · I = L |I ∩ z_j| / (L - 1 + |z_j|)
//   vigilance          |I ∩ z_J| / |I| >= ρ
//   fast learning      z_J <- I ∩ z_J; committing a node copies the input, z = I
// Uncommitted nodes have z = 1, so their bottom-up weights take the largest value the theory
// allows, L / (L - 1 + M): T_u = L |I| / (L - 1 + M). They come after the committed nodes and
// lose ties; ties between committed nodes go to the lowest index.
//
// Capacity is fixed at construction; train_one() never allocates or throws.
// Not thread-safe: one thread owns a network.
#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "nnc/input_check.hpp"

namespace rac::nnc {

enum class Art1Status : std::uint8_t {
  kResonated = 0,
  kNewCategory = 1,
  kCapacityFull = 2,
  kInvalidInput = 3,
};

struct Art1Result {
  Art1Status status = Art1Status::kInvalidInput;
  Eigen::Index category = -1;  ///< 0-based node that learnt (or would code) the input, or -1
  bool changed = false;        ///< the template changed (always true for a new category)
  InputCheck check;
};

class Art1 {
 public:
  /// @param features M > 0, @param capacity nodes > 0, @param choice_l L > 1 (finite)
  /// @throw ParameterError on a value out of range. Allocates everything here.
  Art1(Eigen::Index features, Eigen::Index capacity, double choice_l);

  /// Presents I with vigilance rho in [0, 1] and learns it. Never allocates or throws.
  [[nodiscard]] Art1Result train_one(const Eigen::Ref<const Eigen::VectorXd>& input,
                                     double rho) noexcept;

  [[nodiscard]] Eigen::Index features() const noexcept { return templates_.rows(); }
  [[nodiscard]] Eigen::Index capacity() const noexcept { return templates_.cols(); }
  [[nodiscard]] Eigen::Index committed() const noexcept { return committed_; }
  [[nodiscard]] double choice_l() const noexcept { return l_; }
  /// Top-down template z_j (0/1 values) of committed node j.
  [[nodiscard]] auto template_of(Eigen::Index j) const noexcept { return templates_.col(j); }
  void clear() noexcept { committed_ = 0; }

 private:
  [[nodiscard]] Eigen::Index next_choice(double input_norm) const noexcept;

  double l_;
  Eigen::Index committed_ = 0;
  Eigen::MatrixXd templates_;  // M x capacity, 0/1
  Eigen::VectorXd sizes_;      // |z_j|
  Eigen::VectorXd overlap_;    // |I ∩ z_j| for the current input
  Eigen::VectorXd choice_;     // T_j for the current input
  std::vector<std::uint8_t> reset_;
};

/// @throw ParameterError unless rho is in [0, 1].
void validate_art1_vigilance(double rho);

}  // namespace rac::nnc
