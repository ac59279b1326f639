#pragma once
// The scenario port: what only a simulated cell can do to the world the controller works in —
// choose the parts, place them at an insertion's start offset, home the arm, and inject VAL and
// JR3 faults. The simulated cell implements it over cellsim's supervisor commands (PARTS, PLACE,
// HOME, FAULT, SENSOR; rt/cell/campaign/simulated_scenario.hpp). On the hardware the operator sets
// the parts up and faults are real: hardware_scenario() refuses each command with a reason that
// says so, and stages an insertion by doing nothing (the parts are where the operator put them).
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>

#include "io/val/supervisor_terminal.hpp"
#include "rt/cell/faults/inject_spec.hpp"
#include "rt/cell/insertion/cell_ports.hpp"
#include "rt/cell/insertion/insertion_plan.hpp"

namespace rac::cell {

/// What came of a scenario command.
struct ScenarioReply {
  bool ok = false;
  std::string sent;             // what was asked, in the report's words ("VAL fault drop@+1", ...)
  std::string error;            // why not, when !ok
  std::uint64_t val_cycle = 0;  // a VAL fault: VAL's session cycle for it (0: not said)
};

class ScenarioPort {
 public:
  virtual ~ScenarioPort() = default;
  /// "" when this cell can inject VAL and JR3 faults, else the reason it cannot.
  [[nodiscard]] virtual std::string fault_refusal() const = 0;
  /// Sets the scene for one insertion (parts, start offset). @throw std::runtime_error (a
  /// CampaignError from the simulated cell) when the simulator refuses.
  virtual void stage(const InsertionPlan& plan) = 0;
  /// Takes the arm home (before a reset that repositions the cell).
  virtual ScenarioReply home() = 0;
  /// Plans a VAL fault `cycles_ahead` cycles into the running session.
  virtual ScenarioReply val_fault(const InjectSpec& spec, std::uint64_t cycles_ahead) = 0;
  /// Injects a JR3 fault now; `before_send` is given the simulator's command just before it
  /// goes (so a trip it causes at once is already known to follow it).
  virtual ScenarioReply sensor_fault(
      const InjectSpec& spec, const std::function<void(const std::string&)>& before_send) = 0;
  /// Clears VAL's fault plan (it counts cycles within a session).
  virtual ScenarioReply clear_val_faults() = 0;
  /// VAL's last cycle of the present or last session, nullopt if it does not say.
  virtual std::optional<std::uint64_t> val_session_cycle() = 0;
  /// The simulated contact state for the traces (nullptr: none to ask).
  virtual ContactProbe* contact_probe() = 0;
};

/// How the controller sends a supervisor command (the scenario port's only way to the cell).
using SupervisorCall = std::function<val::SupervisorReply(const std::string&)>;
/// Builds a cell's scenario port over its supervisor line (CellLinks::scenario).
using ScenarioFactory = std::function<std::unique_ptr<ScenarioPort>(SupervisorCall)>;

/// The hardware's port: refuses every scenario command, stages nothing.
[[nodiscard]] std::unique_ptr<ScenarioPort> hardware_scenario();

}  // namespace rac::cell
