#include "nnc/art1.hpp"

#include <cmath>
#include <string>

#include "nnc/errors.hpp"

namespace rac::nnc {

Art1::Art1(Eigen::Index features, Eigen::Index capacity, double choice_l) : l_(choice_l) {
  if (features <= 0) throw ParameterError("ART-1 needs at least one input feature");
  if (capacity <= 0) throw ParameterError("ART-1 capacity must be at least 1 node");
  if (!(std::isfinite(choice_l) && choice_l > 1)) {
    throw ParameterError("ART-1 choice parameter L must be a finite value > 1, got " +
                         std::to_string(choice_l));
  }
  templates_.setOnes(features, capacity);
  sizes_.setZero(capacity);
  overlap_.setZero(capacity);
  choice_.setZero(capacity);
  reset_.assign(static_cast<std::size_t>(capacity), 0);
}

void validate_art1_vigilance(double rho) {
  if (!(rho >= 0.0 && rho <= 1.0)) {
    throw ParameterError("ART-1 vigilance rho must be in [0, 1], got " + std::to_string(rho));
  }
}

Eigen::Index Art1::next_choice(double input_norm) const noexcept {
  Eigen::Index best = -1;
  double best_choice = 0.0;
  for (Eigen::Index j = 0; j < committed_; ++j) {
    if (reset_[static_cast<std::size_t>(j)] == 0 && (best < 0 || choice_[j] > best_choice)) {
      best = j;
      best_choice = choice_[j];
    }
  }
  const double uncommitted = l_ * input_norm / (l_ - 1.0 + static_cast<double>(features()));
  if (committed_ < capacity() && (best < 0 || uncommitted > best_choice)) return committed_;
  return best;
}

Art1Result Art1::train_one(const Eigen::Ref<const Eigen::VectorXd>& input, double rho) noexcept {
  Art1Result result;
  result.check = check_binary(input, features());
  if (!result.check.ok()) return result;
  const double input_norm = input.sum();
  for (Eigen::Index j = 0; j < committed_; ++j) {
    overlap_[j] = templates_.col(j).cwiseProduct(input).sum();
    choice_[j] = l_ * overlap_[j] / (l_ - 1.0 + sizes_[j]);
    reset_[static_cast<std::size_t>(j)] = 0;
  }
  for (;;) {
    const Eigen::Index j = next_choice(input_norm);
    if (j < 0) {
      result.status = Art1Status::kCapacityFull;
      return result;
    }
    if (j == committed_) {  // the uncommitted node: z = I
      templates_.col(j) = input;
      sizes_[j] = input_norm;
      ++committed_;
      return {Art1Status::kNewCategory, j, true, {}};
    }
    if (overlap_[j] / input_norm >= rho) {
      result.changed = overlap_[j] != sizes_[j];  // I ∩ z_J is a strict subset of z_J
      templates_.col(j) = templates_.col(j).cwiseProduct(input);
      sizes_[j] = overlap_[j];
      result.status = Art1Status::kResonated;
      result.category = j;
      return result;
    }
    reset_[static_cast<std::size_t>(j)] = 1;
  }
}

}  // namespace rac::nnc
