#pragma once
// The simulated cell's scenario port (rt/cell/controller/scenario_port.hpp): each command as
// cellsim's supervisor line understands it — PARTS, PLACE, HOME, TRUTH (io/sim/simulated_cell.cpp),
// the simulated VAL's FAULT and STATUS (io/val/sim/fault_plan.hpp) and the simulated JR3's
// SENSOR (io/sim/dsp_fault_injector.hpp).
#include <cstdint>
#include <memory>
#include <string>

#include "rt/cell/controller/scenario_port.hpp"

namespace rac::cell {

/// The simulated VAL's fault for a campaign fault (its FAULT command's argument, `cycles_ahead`
/// cycles into the session), or "" for a kind VAL does not inject.
[[nodiscard]] std::string val_fault_text(const InjectSpec& spec, std::uint64_t cycles_ahead);
/// cellsim's SENSOR command for a campaign fault, or "" for a kind the JR3 does not inject.
[[nodiscard]] std::string sensor_fault_command(const InjectSpec& spec);

/// The port over cellsim's supervisor line (CellLinks::scenario of a SimulatedCell).
[[nodiscard]] std::unique_ptr<ScenarioPort> simulated_scenario(SupervisorCall supervisor);

}  // namespace rac::cell
