#include "nnc/fuzzy_art.hpp"

#include <algorithm>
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
  heap_.assign(static_cast<std::size_t>(capacity), 0);
}

namespace {
/// Column-major weights seen with a compile-time row count when 2M is 12 (the cell's 6 F/T
/// inputs): the min/sum over a column then unrolls into straight vector code.
template <int kRows>
using Columns = Eigen::Map<const Eigen::Matrix<double, kRows, Eigen::Dynamic>>;
template <int kRows>
using Column = Eigen::Map<const Eigen::Matrix<double, kRows, 1>>;
}  // namespace

template <int kRows>
void FuzzyArt::sweep(const double* input) noexcept {
  const Eigen::Index rows = 2 * features_;
  const Columns<kRows> w(weights_.data(), rows, committed_);
  const Column<kRows> in(input, rows);
  for (Eigen::Index j = 0; j < committed_; ++j) {
    overlap_[j] = w.col(j).cwiseMin(in).sum();
    choice_[j] = overlap_[j] / (alpha_ + norms_[j]);
  }
}

void FuzzyArt::begin_search(const Eigen::Ref<const Eigen::VectorXd>& coded) noexcept {
  assert(coded.size() == 2 * features_);
  input_ = coded.data();
  if (features_ == 6) {
    sweep<12>(input_);
  } else {
    sweep<Eigen::Dynamic>(input_);
  }
  std::fill(reset_.begin(), reset_.begin() + committed_, std::uint8_t{0});
  scanned_ = false;
  heap_built_ = false;
}

double FuzzyArt::uncommitted_choice() const noexcept {
  const double m = static_cast<double>(features_);
  return m / (alpha_ + 2.0 * m);
}

Eigen::Index FuzzyArt::next_choice() noexcept {
  Eigen::Index best = kNone;
  if (!scanned_) {  // most searches end at their first candidate: one linear scan
    scanned_ = true;
    for (Eigen::Index j = 0; j < committed_; ++j) {
      if (reset_[static_cast<std::size_t>(j)] == 0 && (best == kNone || before(j, best))) best = j;
    }
  } else {
    const auto later = [this](Eigen::Index a, Eigen::Index b) { return before(b, a); };
    if (!heap_built_) {
      heap_size_ = 0;
      for (Eigen::Index j = 0; j < committed_; ++j) {
        if (reset_[static_cast<std::size_t>(j)] == 0) heap_[heap_size_++] = j;
      }
      std::make_heap(heap_.begin(), heap_.begin() + static_cast<std::ptrdiff_t>(heap_size_), later);
      heap_built_ = true;
    }
    while (heap_size_ > 0 && reset_[static_cast<std::size_t>(heap_.front())] != 0) {
      std::pop_heap(heap_.begin(), heap_.begin() + static_cast<std::ptrdiff_t>(heap_size_), later);
      --heap_size_;
    }
    if (heap_size_ > 0) best = heap_.front();
  }
  if (committed_ < capacity() && (best == kNone || uncommitted_choice() > choice_[best])) {
    return kUncommitted;
  }
  return best;
}

template <int kRows>
Eigen::Index FuzzyArt::best_match_fixed(const double* input, double rho) const noexcept {
  const Eigen::Index rows = 2 * features_;
  const Columns<kRows> w(weights_.data(), rows, committed_);
  const Column<kRows> in(input, rows);
  Eigen::Index best = kNone;
  double best_choice = 0.0;
  for (Eigen::Index j = 0; j < committed_; ++j) {
    const double overlap = w.col(j).cwiseMin(in).sum();
    const double choice = overlap / (alpha_ + norms_[j]);
    if (overlap / static_cast<double>(features_) >= rho &&
        (best == kNone || choice > best_choice)) {
      best = j;
      best_choice = choice;
    }
  }
  return best;
}

Eigen::Index FuzzyArt::best_match(const Eigen::Ref<const Eigen::VectorXd>& coded,
                                  double rho) const noexcept {
  assert(coded.size() == 2 * features_);
  return features_ == 6 ? best_match_fixed<12>(coded.data(), rho)
                        : best_match_fixed<Eigen::Dynamic>(coded.data(), rho);
}

Eigen::Index FuzzyArt::commit() noexcept {
  assert(committed_ < capacity() && input_ != nullptr);
  const Eigen::Index j = committed_++;
  weights_.col(j) = Eigen::Map<const Eigen::VectorXd>(input_, 2 * features_);
  // |w| is always the same sum of the stored column (here and in learn()), never the
  // algebraic |I| = M: x + (1 - x) need not round to exactly 1, and a norm that differed by
  // one ulp between a fresh node and a relearnt one would change tie-breaks.
  norms_[j] = weights_.col(j).sum();
  reset_[static_cast<std::size_t>(j)] = 1;  // not a candidate again in this search
  return j;
}

bool FuzzyArt::learn(Eigen::Index j) noexcept {
  assert(j >= 0 && j < committed_ && input_ != nullptr);
  const Eigen::Map<const Eigen::VectorXd> input(input_, 2 * features_);
  auto w = weights_.col(j);
  bool changed = false;
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    // β (I ∧ w) + (1 - β) w written as w - β (w - I ∧ w): with rounding it can never exceed
    // w (weights never increase), and fast learning (β = 1) takes I ∧ w exactly.
    const double fuzzy_and = std::min(input[i], w[i]);
    const double updated = beta_ == 1.0 ? fuzzy_and : w[i] - beta_ * (w[i] - fuzzy_and);
    changed = changed || updated != w[i];
    w[i] = updated;
  }
  norms_[j] = w.sum();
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
