#pragma once
// What one insertion is asked to do: the parts, the start offset from the hole centre and the
// learning state. A campaign file (campaign/campaign_plan.hpp) is a list of these; the console
// builds one from its session. The insertion's own type: rt/cell/insertion needs nothing of
// the campaign to run one.
#include <array>
#include <string>

#include "nnc/learning_state.hpp"

namespace rac::cell {

struct InsertionPlan {
  std::string parts;
  std::array<double, 3> offset{};  // dx [mm], dy [mm], dRz [deg]
  nnc::LearningState learning = nnc::LearningState::kOn;
  std::string envelope;  // random campaigns: the envelope's name
};

}  // namespace rac::cell
