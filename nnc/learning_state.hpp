#pragma once
// Learning states per insertion (BRIEF, "The NNC"):
//   ON    learn; the network uses the whole knowledge base (PKB + EKB)
//   OFF   learning inhibited; the network uses the PKB only (learnt pairs are kept, unused)
//   START drop every learnt pair (back to the PKB), then learn
//   STOP  keep the EKB and use it, learn no more (freeze)
#include <cstdint>
#include <optional>
#include <string_view>

namespace rac::nnc {

enum class LearningState : std::uint8_t { kOn = 0, kOff = 1, kStart = 2, kStop = 3 };

/// "ON", "OFF", "START", "STOP".
std::string_view to_string(LearningState s) noexcept;
/// Inverse of to_string(), case-insensitive ("on" works). nullopt if unknown: the caller
/// refuses the text, naming it and learning_state_names(). The code base's only parser of
/// learning states (campaign files, the console, reports read back).
std::optional<LearningState> parse_learning_state(std::string_view text) noexcept;
/// "ON, OFF, START, STOP": what parse_learning_state() accepts, for error messages.
std::string_view learning_state_names() noexcept;

/// True for ON and START.
constexpr bool learns(LearningState s) noexcept {
  return s == LearningState::kOn || s == LearningState::kStart;
}
/// True for OFF: the network is built from the PKB alone.
constexpr bool uses_pkb_only(LearningState s) noexcept { return s == LearningState::kOff; }

}  // namespace rac::nnc
