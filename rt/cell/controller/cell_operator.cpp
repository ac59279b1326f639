// The operator's actions on the controller: reset, bias, inject, the knowledge base, teach,
// the insertion's run-time parameters.
#include <stdexcept>

#include "nnc/kb_file.hpp"
#include "rt/cell/controller/cell_impl.hpp"
#include "rt/cell/safety/safety_table.hpp"

namespace rac::cell {
namespace {

// How long reset() lets a fault's condition go away (a thawing DSP, a filter decaying from
// a saturated channel) before it judges each cause.
constexpr rt::Nanos kResetSettle = rt::kNanosPerSecond;
// The live sensor conditions behind a sensor fault or a force limit.
constexpr std::uint32_t kSensorConditions = sample_flag::kStale | sample_flag::kDspError |
                                            sample_flag::kSaturated | sample_flag::kOverForceNow;

}  // namespace

WrenchSample CellController::Impl::settle_sensor_for_reset() {
  // A condition still there (a frozen DSP, a saturated channel, a filter still decaying from
  // the rail) would latch again at once; and while the sensor fault stays latched its
  // readings trip no force limit. So wait, up to kResetSettle, for the live condition to go,
  // and only then acknowledge the latches.
  const rt::Nanos give_up = clock.now() + kResetSettle;
  while ((sampler.latest().read().flags & kSensorConditions) != 0 && clock.now() < give_up) {
    clock.sleep_until(clock.now() + rt::kNanosPerMilli);
  }
  sampler.request_clear_latches();
  // Give the sampler a few cycles to clear its latches and re-evaluate.
  clock.sleep_until(clock.now() + 10 * rt::kNanosPerMilli);
  return sampler.latest().read();  // this thread is the mailbox's reader
}

Safety::ResetResult CellController::reset(bool acknowledge_estop) {
  Impl& m = *impl_;
  const auto& link = m.motion_port->status();
  // A broken line stays broken until it is reopened: neither the abort it caused nor the lost
  // link is gone.
  const bool line_ok = link.state != LinkState::kLineBroken;
  m.alter->clear_fault();
  const WrenchSample latest = m.settle_sensor_for_reset();
  ClearFacts facts;  // what each cause's safety table row asks of the reset
  facts.force_below_limit = !latest.has(sample_flag::kOverForceNow);
  facts.sensor_healthy = !latest.has(sample_flag::kStale) && !latest.has(sample_flag::kDspError) &&
                         !latest.has(sample_flag::kSaturated);
  facts.line_whole = line_ok;
  facts.link_fault_cleared = !m.alter->fault();
  facts.estop_acknowledged = acknowledge_estop;
  return m.safety.reset([&](SafetyCause c) { return condition_gone(c, facts); });
}

bool CellController::bias_now() { return impl_->sensor_port->bias().has_value(); }

void CellController::inject(const InjectSpec& spec) {
  Impl& m = *impl_;
  const CellFaultFacts facts{m.scenario->fault_refusal(), m.clock.kind() == rt::ClockKind::kSim,
                             m.insertions_run.load(std::memory_order_acquire),
                             m.alter->cycles_answered()};
  FaultScheduler::check(spec, facts);
  if (spec.kind == FaultKind::kAlterStall) {
    // The host's stall acts in the ALTER thread; the scheduler keeps its window (attribution).
    const auto count = static_cast<std::uint32_t>(spec.count.value_or(1));
    if (!m.alter->add_stall(rt::from_millis(*spec.millis), *spec.cycle, count)) {
      throw InjectSpecError(spec.text + ": " + std::to_string(HostFaultPlan::kMaxStalls) +
                            " stalls are planned already");
    }
  }
  m.faults.plan(spec);
  m.events.log("planned " + spec.text);
}

void CellController::load_knowledge_base(const std::filesystem::path& file) {
  Impl& m = *impl_;
  const nnc::KnowledgeBase kb = nnc::load_knowledge_base(file, m.profile.learning.kb_capacity);
  m.nnc = std::make_unique<nnc::NncController>(m.profile.learning, kb.scaling(), kb);
  m.refresh_status();
  m.events.log("knowledge base loaded: " + file.string() + " (" + std::to_string(kb.size()) +
               " pairs)");
}

void CellController::save_knowledge_base(const std::filesystem::path& file) const {
  nnc::save_knowledge_base(impl_->nnc->knowledge_base(), file,
                           "saved by rac (profile " + impl_->profile.name + ")");
}

void CellController::teach(nnc::Motion motion) {
  Impl& m = *impl_;
  const auto reading = m.sensor_port->read_steady();
  if (!reading) throw std::runtime_error("no steady reading to teach (sensor fault or safe state)");
  nnc::KnowledgeBase kb = m.nnc->knowledge_base();
  if (kb.learnt_size() > 0)
    throw std::runtime_error(
        "teach adds primitive pairs: drop the learnt ones first (learn start)");
  kb.add_primitive(kb.scaling().scale(reading->wrench).values, motion);
  m.nnc = std::make_unique<nnc::NncController>(m.profile.learning, kb.scaling(), kb);
  m.events.log("taught " + std::string(nnc::to_string(motion)));
}

InsertionConfig CellController::insertion_params() const {
  std::lock_guard lock(impl_->params_mutex);
  return impl_->pending_insertion;
}

void CellController::update_insertion_params(const std::function<void(InsertionConfig&)>& change) {
  std::lock_guard lock(impl_->params_mutex);
  change(impl_->pending_insertion);
}

}  // namespace rac::cell
