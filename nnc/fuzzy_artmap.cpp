#include "nnc/fuzzy_artmap.hpp"

#include <cmath>
#include <string>

#include "nnc/complement_code.hpp"
#include "nnc/errors.hpp"

namespace rac::nnc {
namespace {
void require_unit(double value, const char* name) {
  if (!(value >= 0.0 && value <= 1.0)) {
    throw ParameterError(std::string(name) + " must be in [0, 1], got " + std::to_string(value));
  }
}
}  // namespace

void validate(const FamParams& params) {
  if (!(std::isfinite(params.alpha) && params.alpha > 0)) {
    throw ParameterError("alpha must be a finite value > 0, got " + std::to_string(params.alpha));
  }
  if (!(params.beta > 0 && params.beta <= 1)) {
    throw ParameterError("beta must be in (0, 1], got " + std::to_string(params.beta));
  }
  require_unit(params.rho_a, "rho_a");
  require_unit(params.rho_ab, "rho_ab");
  require_unit(params.rho_b, "rho_b");
  require_unit(params.epsilon, "epsilon");
  if (params.epochs < 1 || params.epochs > kMaxEpochs) {
    throw ParameterError("epochs must be from 1 to " + std::to_string(kMaxEpochs) + ", got " +
                         std::to_string(params.epochs));
  }
}

FuzzyArtmap::FuzzyArtmap(Eigen::Index features_a, Eigen::Index features_b, Eigen::Index capacity_a,
                         Eigen::Index capacity_b, const FamParams& params)
    : params_((validate(params), params)),
      art_a_(features_a, capacity_a, params.alpha, params.beta),
      art_b_(features_b, capacity_b, params.alpha, params.beta),
      map_(static_cast<std::size_t>(capacity_a), kNoLabel),
      coded_a_(2 * features_a),
      coded_b_(2 * features_b) {}

void FuzzyArtmap::clear() noexcept {
  art_a_.clear();
  art_b_.clear();
}

TrainResult FuzzyArtmap::train_one(const Eigen::Ref<const Eigen::VectorXd>& a,
                                   const Eigen::Ref<const Eigen::VectorXd>& b) noexcept {
  TrainResult result;
  result.check = check_unit_interval(a, art_a_.features());
  if (result.check.ok()) result.check = check_unit_interval(b, art_b_.features());
  if (!result.check.ok()) return result;

  complement_code(b, coded_b_);
  const FuzzyArt::Outcome label = art_b_.present(coded_b_, params_.rho_b);
  if (label.node == FuzzyArt::kNone) {
    result.status = TrainStatus::kCapacityFull;
    return result;
  }
  result.category_b = label.node;
  result.changed = label.changed;
  complement_code(a, coded_a_);
  return search_art_a(label.node, result);
}

TrainResult FuzzyArtmap::search_art_a(Eigen::Index label, TrainResult result) noexcept {
  double rho = params_.rho_a;  // baseline vigilance, restored for every new input
  art_a_.begin_search(coded_a_);
  for (;;) {
    const Eigen::Index j = art_a_.next_choice();
    if (j == FuzzyArt::kNone) {
      result.status = TrainStatus::kCapacityFull;
      return result;
    }
    if (j == FuzzyArt::kUncommitted) {
      result.category_a = art_a_.commit();
      map_[static_cast<std::size_t>(result.category_a)] = label;
      result.status = TrainStatus::kNewCategory;
      result.changed = true;
      return result;
    }
    const double match = art_a_.match(j);
    if (match < rho) {
      art_a_.reset(j);
      continue;
    }
    auto& mapped = map_[static_cast<std::size_t>(j)];
    const double map_match = mapped == label ? 1.0 : 0.0;  // |y_b ∧ w_ab_J| / |y_b|
    if (map_match >= params_.rho_ab) {
      result.changed = art_a_.learn(j) || result.changed;
      if (mapped != label) {  // only with rho_ab = 0: w_ab_J ∧ y_b is all zero
        result.changed = result.changed || mapped != kNoLabel;
        mapped = kNoLabel;
      }
      result.category_a = j;
      result.status = TrainStatus::kResonated;
      return result;
    }
    ++result.mismatches;  // match tracking
    rho = match + params_.epsilon;
    art_a_.reset(j);
    if (rho > 1.0) {
      result.status = TrainStatus::kShutdown;
      return result;
    }
  }
}

EpochReport FuzzyArtmap::train_epoch(const Eigen::Ref<const Eigen::MatrixXd>& a,
                                     const Eigen::Ref<const Eigen::MatrixXd>& b) noexcept {
  EpochReport report;
  const Eigen::Index n = std::min(a.cols(), b.cols());
  for (Eigen::Index i = 0; i < n; ++i) {
    const TrainResult r = train_one(a.col(i), b.col(i));
    ++report.presented;
    report.mismatches += r.mismatches;
    report.changed = report.changed || !r.stable();
    if (r.status == TrainStatus::kNewCategory) ++report.new_categories;
    if (r.status == TrainStatus::kShutdown || r.status == TrainStatus::kCapacityFull ||
        r.status == TrainStatus::kInvalidInput) {
      ++report.not_learnt;
    }
    if (r.status == TrainStatus::kInvalidInput && report.first_failure < 0) {
      report.first_failure = i;
    }
  }
  return report;
}

Prediction FuzzyArtmap::predict(const Eigen::Ref<const Eigen::VectorXd>& a) noexcept {
  Prediction out;
  out.check = check_unit_interval(a, art_a_.features());
  if (!out.check.ok()) {
    out.status = PredictStatus::kInvalidInput;
    return out;
  }
  complement_code(a, coded_a_);
  const Eigen::Index best = art_a_.best_match(coded_a_, params_.rho_a);
  out.category_a = best == FuzzyArt::kNone ? -1 : best;
  if (out.category_a < 0 || label_of(out.category_a) == kNoLabel) return out;
  out.category_b = label_of(out.category_a);
  out.status = PredictStatus::kPredicted;
  return out;
}

}  // namespace rac::nnc
