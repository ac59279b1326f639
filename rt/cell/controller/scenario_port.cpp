#include "rt/cell/controller/scenario_port.hpp"

namespace rac::cell {
namespace {

class HardwareScenario final : public ScenarioPort {
 public:
  std::string fault_refusal() const override { return "needs the simulated cell"; }
  // The operator set the parts up at the start offset: nothing to do.
  void stage(const InsertionPlan&) override {}
  ScenarioReply home() override { return refuse("home the arm"); }
  ScenarioReply val_fault(const InjectSpec& spec, std::uint64_t) override {
    return refuse("inject the VAL fault " + spec.text);
  }
  ScenarioReply sensor_fault(const InjectSpec& spec,
                             const std::function<void(const std::string&)>&) override {
    return refuse("inject the sensor fault " + spec.text);
  }
  ScenarioReply clear_val_faults() override { return refuse("clear VAL's fault plan"); }
  std::optional<std::uint64_t> val_session_cycle() override { return std::nullopt; }
  ContactProbe* contact_probe() override { return nullptr; }

 private:
  static ScenarioReply refuse(const std::string& what) {
    return {false, "", "the hardware cell cannot " + what + " (it needs the simulated cell)", 0};
  }
};

}  // namespace

std::unique_ptr<ScenarioPort> hardware_scenario() { return std::make_unique<HardwareScenario>(); }

}  // namespace rac::cell
