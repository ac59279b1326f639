#include "nnc/fuzzy_art.hpp"

#include <cassert>
#include <cmath>
#include <string>

#include "nnc/errors.hpp"

namespace rac::nnc {

FuzzyArt::FuzzyArt(Eigen::Index features, Eigen::Index capacity, double alpha, double beta)
    : features_(features), alpha_(alpha), beta_(beta) {
  if (features <= 0) throw ParameterError("Fuzzy ART needs at least one input feature");
  if (capacity <= 0) throw ParameterError("Fuzzy ART capacity must be at least 1 node");
  if (!(std::isfinite(alpha) && alpha > 0)) {
    throw ParameterError("choice parameter alpha must be a finite value > 0, got " +
                         std::to_string(alpha));
  }
  if (!(beta > 0 && beta <= 1)) {
    throw ParameterError("learning rate beta must be in (0, 1], got " + std::to_string(beta));
  }
  weights_.setOnes(2 * features, capacity);
  norms_.setZero(capacity);
  overlap_.setZero(capacity);
  choice_.setZero(capacity);
  reset_.assign(static_cast<std::size_t>(capacity), 0);
}

void FuzzyArt::begin_search(const Eigen::Ref<const Eigen::VectorXd>& coded) noexcept {
  assert(coded.size() == 2 * features_);
  input_ = coded.data();
  const Eigen::Map<const Eigen::VectorXd> input(input_, 2 * features_);
  // One contiguous column per node: the inner min/sum vectorises and has no branch.
  for (Eigen::Index j = 0; j < committed_; ++j) {
    overlap_[j] = weights_.col(j).cwiseMin(input).sum();
  }
  choice_.head(committed_) =
      overlap_.head(committed_).cwiseQuotient((norms_.head(committed_).array() + alpha_).matrix());
  std::fill(reset_.begin(), reset_.begin() + committed_, std::uint8_t{0});
}

double FuzzyArt::uncommitted_choice() const noexcept {
  const double m = static_cast<double>(features_);
  return m / (alpha_ + 2.0 * m);
}

Eigen::Index FuzzyArt::next_choice() const noexcept {
  Eigen::Index best = kNone;
  double best_choice = 0.0;
  for (Eigen::Index j = 0; j < committed_; ++j) {
    // Strict '>' keeps the lowest index on ties.
    if (reset_[static_cast<std::size_t>(j)] == 0 && (best == kNone || choice_[j] > best_choice)) {
      best = j;
      best_choice = choice_[j];
    }
  }
  if (committed_ < capacity() && (best == kNone || uncommitted_choice() > best_choice)) {
    return kUncommitted;
  }
  return best;
}

Eigen::Index FuzzyArt::commit() noexcept {
  assert(committed_ < capacity() && input_ != nullptr);
  const Eigen::Index j = committed_++;
  weights_.col(j) = Eigen::Map<const Eigen::VectorXd>(input_, 2 * features_);
  norms_[j] = static_cast<double>(features_);  // |I| = M for complement-coded inputs
  reset_[static_cast<std::size_t>(j)] = 1;     // not a candidate again in this search
  return j;
}

bool FuzzyArt::learn(Eigen::Index j) noexcept {
  assert(j >= 0 && j < committed_ && input_ != nullptr);
  const Eigen::Map<const Eigen::VectorXd> input(input_, 2 * features_);
  auto w = weights_.col(j);
  bool changed = false;
  double norm = 0.0;
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    // β (I ∧ w) + (1 - β) w written as w - β (w - I ∧ w): with rounding it can never exceed
    // w (weights never increase), and fast learning (β = 1) takes I ∧ w exactly.
    const double fuzzy_and = std::min(input[i], w[i]);
    const double updated = beta_ == 1.0 ? fuzzy_and : w[i] - beta_ * (w[i] - fuzzy_and);
    changed = changed || updated != w[i];
    w[i] = updated;
    norm += updated;
  }
  norms_[j] = norm;
  return changed;
}

FuzzyArt::Outcome FuzzyArt::present(const Eigen::Ref<const Eigen::VectorXd>& coded,
                                    double rho) noexcept {
  begin_search(coded);
  for (;;) {
    const Eigen::Index j = next_choice();
    if (j == kNone) return {};
    if (j == kUncommitted) return {commit(), true, true};
    if (match(j) >= rho) return {j, false, learn(j)};
    reset(j);
  }
}

}  // namespace rac::nnc
