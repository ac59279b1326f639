#include "nnc/learning_profile.hpp"

#include "nnc/errors.hpp"

namespace rac::nnc {

std::string_view to_string(RetrainMode m) noexcept {
  return m == RetrainMode::kFullRebuild ? "full" : "incremental";
}

std::optional<RetrainMode> parse_retrain_mode(std::string_view text) noexcept {
  if (text == "full") return RetrainMode::kFullRebuild;
  if (text == "incremental") return RetrainMode::kIncremental;
  return std::nullopt;
}

void validate(const LearningProfile& profile) {
  validate(profile.network);
  validate(profile.selection);
  if (profile.kb_capacity == 0) throw ParameterError("kb_capacity must be at least 1 pair");
  if (profile.kb_capacity > 1'000'000) {
    throw ParameterError("kb_capacity above 1000000 pairs is not supported");
  }
}

}  // namespace rac::nnc
