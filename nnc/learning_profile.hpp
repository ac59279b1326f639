#pragma once
// The learning profile: every rule and parameter of on-line learning, as one plain struct the
// integration fills from a TOML file. The defaults are the original cell's rules, verbatim.
// Extension points for later profiles (extra guards): add fields to SelectionRules (booleans
// and thresholds that default to "off"), or a new RetrainMode.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string_view>

#include "nnc/fuzzy_artmap.hpp"
#include "nnc/selection.hpp"

namespace rac::nnc {

enum class RetrainMode : std::uint8_t {
  kFullRebuild = 0,  ///< the cell's rule: clear the network, present the whole KB `epochs` times
  kIncremental = 1,  ///< present only the newly accepted pair once to the current network
};

/// "full", "incremental".
std::string_view to_string(RetrainMode m) noexcept;
std::optional<RetrainMode> parse_retrain_mode(std::string_view text) noexcept;

struct LearningProfile {
  FamParams network;         ///< α, β, ρ̄_a, ρ_ab, ρ_b, ε, epochs
  SelectionRules selection;  ///< when a pair is learnt, recalled, or an error
  RetrainMode retrain = RetrainMode::kFullRebuild;
  std::size_t kb_capacity = 1024;  ///< maximum pairs (PKB + learnt), reserved up front
  /// Maximum ART_a categories; 0 = kb_capacity · epochs (the most a full rebuild can commit).
  std::size_t category_capacity = 0;
};

/// @throw ParameterError naming the offending field.
void validate(const LearningProfile& profile);

}  // namespace rac::nnc
