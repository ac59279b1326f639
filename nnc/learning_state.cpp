#include "nnc/learning_state.hpp"

#include <array>
#include <cctype>

namespace rac::nnc {
namespace {
constexpr std::array<std::string_view, 4> kStateNames = {"ON", "OFF", "START", "STOP"};

bool equal_ignoring_case(std::string_view a, std::string_view b) noexcept {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i) {
    if (std::toupper(static_cast<unsigned char>(a[i])) != b[i]) return false;
  }
  return true;
}
}  // namespace

std::string_view to_string(LearningState s) noexcept {
  return kStateNames[static_cast<std::size_t>(s)];
}

std::optional<LearningState> parse_learning_state(std::string_view text) noexcept {
  for (std::size_t i = 0; i < kStateNames.size(); ++i) {
    if (equal_ignoring_case(text, kStateNames[i])) return static_cast<LearningState>(i);
  }
  return std::nullopt;
}

std::string_view learning_state_names() noexcept { return "ON, OFF, START, STOP"; }

}  // namespace rac::nnc
