#pragma once
// The desk's periodic status message (every 250 ms): the safety state and its causes in
// words, the ALTER link's counters and its turnaround distribution, and the controller's
// status line (clock, profile, knowledge base, insertion, step). Read from the controller's
// any-thread accessors only (atomics, the status snapshot): never from an RT thread's state.
#include <string>

#include "rt/cell/controller/cell_controller.hpp"

namespace rac::cell::desk {

/// One safety cause in an operator's words ("force limit reached: 15.3 lb").
[[nodiscard]] std::string cause_in_words(const SafetyEvent& event);

/// {"type":"status", "safety":{...}, "link":{...}, "cell":{key: value, ...}}. Any thread.
[[nodiscard]] std::string status_message(CellController& cell);

}  // namespace rac::cell::desk
