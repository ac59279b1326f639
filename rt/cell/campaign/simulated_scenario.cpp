#include "rt/cell/campaign/simulated_scenario.hpp"

#include <cstdio>
#include <cstdlib>
#include <utility>

#include "rt/cell/campaign/campaign_plan.hpp"
#include "rt/cell/controller/supervisor_contact_probe.hpp"

namespace rac::cell {
namespace {

// How long saturate@... holds its channel at the ADC rail: an overload burst. Long enough for
// the sampler to see it at any rate (it trips in the first cycle), short enough that the
// operator's reset after it finds the sensor healthy again.
constexpr double kSaturationBurstMs = 100.0;

// The session cycle VAL planned a fault for, from its reply "Fault planned: drop@101"; 0 when
// the reply does not say.
std::uint64_t planned_cycle(const val::SupervisorReply& reply) {
  for (const auto& line : reply.lines) {
    const auto at = line.find('@');
    if (line.find("Fault planned") == std::string::npos || at == std::string::npos) continue;
    return std::strtoull(line.c_str() + at + 1, nullptr, 10);
  }
  return 0;
}

ScenarioReply reply_of(const val::SupervisorReply& r, std::string sent) {
  return {r.ok, std::move(sent), r.ok ? "" : r.error, 0};
}

class SimulatedScenario final : public ScenarioPort {
 public:
  explicit SimulatedScenario(SupervisorCall supervisor)
      : supervisor_(std::move(supervisor)), truth_(supervisor_) {}

  std::string fault_refusal() const override { return ""; }

  void stage(const InsertionPlan& plan) override {
    if (plan.parts != current_parts_) {
      const auto r = supervisor_("PARTS " + plan.parts);
      if (!r.ok) throw CampaignError("cellsim refused PARTS " + plan.parts + ": " + r.error);
      current_parts_ = plan.parts;
    }
    char place[96];
    std::snprintf(place, sizeof place, "PLACE %.4f %.4f %.4f", plan.offset[0], plan.offset[1],
                  plan.offset[2]);
    const auto r = supervisor_(place);
    if (!r.ok) throw CampaignError(std::string("cellsim refused ") + place + ": " + r.error);
  }

  ScenarioReply home() override { return reply_of(supervisor_("HOME"), "HOME"); }

  ScenarioReply val_fault(const InjectSpec& spec, std::uint64_t cycles_ahead) override {
    const std::string fault = val_fault_text(spec, cycles_ahead);
    if (fault.empty()) return {false, "", "VAL does not inject " + spec.text, 0};
    const auto r = supervisor_("FAULT " + fault);
    ScenarioReply out = reply_of(r, "VAL fault " + fault);
    if (r.ok) out.val_cycle = planned_cycle(r);
    return out;
  }

  ScenarioReply sensor_fault(const InjectSpec& spec,
                             const std::function<void(const std::string&)>& before_send) override {
    const std::string command = sensor_fault_command(spec);
    if (command.empty()) return {false, "", "the JR3 does not inject " + spec.text, 0};
    if (before_send) before_send(command);
    return reply_of(supervisor_(command), "sensor fault " + command);
  }

  ScenarioReply clear_val_faults() override {
    return reply_of(supervisor_("FAULT CLEAR"), "FAULT CLEAR");
  }

  std::optional<std::uint64_t> val_session_cycle() override {
    const auto r = supervisor_("STATUS");
    for (const auto& line : r.lines) {
      const auto at = line.find(" cycle=");
      if (at == std::string::npos) continue;
      return std::strtoull(line.c_str() + at + 7, nullptr, 10);
    }
    return std::nullopt;
  }

  ContactProbe* contact_probe() override { return &truth_; }

 private:
  SupervisorCall supervisor_;
  SupervisorContactProbe truth_;  // asks cellsim's TRUTH
  std::string current_parts_;     // the parts cellsim has (PARTS only on a change)
};

}  // namespace

std::string val_fault_text(const InjectSpec& spec, std::uint64_t cycles_ahead) {
  const std::string at = "@+" + std::to_string(cycles_ahead);
  switch (spec.kind) {
    case FaultKind::kAlterSqueeze:
      return "squeeze" + at + ":" + std::to_string(*spec.millis);
    case FaultKind::kFrameCorrupt:
      return "badcheck" + at;
    case FaultKind::kGarbage:
      return "garbage" + at + ":64";
    case FaultKind::kDropRequest:
      return "drop" + at;
    case FaultKind::kLineBreak:
      return "break" + at;
    case FaultKind::kValSilent:
      return "silent" + at;
    case FaultKind::kValEStop:
      return "estop" + at;
    case FaultKind::kOversizeFrame:
      return "oversize" + at + ":10240";
    default:
      return "";
  }
}

std::string sensor_fault_command(const InjectSpec& spec) {
  // Drift goes on fz, the axis the insertion loads.
  char buf[96];
  switch (spec.kind) {
    case FaultKind::kSensorFreeze:
      std::snprintf(buf, sizeof buf, "SENSOR FREEZE %.3f", *spec.millis);
      return buf;
    case FaultKind::kSaturate:
      std::snprintf(buf, sizeof buf, "SENSOR SATURATE %s %.0f",
                    std::string(axis_name(*spec.axis)).c_str(), kSaturationBurstMs);
      return buf;
    case FaultKind::kDrift:
      std::snprintf(buf, sizeof buf, "SENSOR DRIFT %.4f fz", *spec.pounds);
      return buf;
    default:
      return "";
  }
}

std::unique_ptr<ScenarioPort> simulated_scenario(SupervisorCall supervisor) {
  return std::make_unique<SimulatedScenario>(std::move(supervisor));
}

}  // namespace rac::cell
