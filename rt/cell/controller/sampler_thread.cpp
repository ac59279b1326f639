#include "rt/cell/controller/sampler_thread.hpp"

#include "rt/cell/safety/safety_table.hpp"
#include "rt/core/sim_clock.hpp"

namespace rac::cell {

SamplerThread::SamplerThread(Sampler& sampler, rt::Clock& clock, Safety& safety,
                             AlterScheduler* alter, double rate_hz)
    : sampler_(sampler),
      clock_(clock),
      safety_(safety),
      alter_(alter),
      period_(static_cast<rt::Nanos>(1e9 / rate_hz)) {}

rt::SetupReport SamplerThread::start(const rt::ThreadSetup& setup) {
  stop_.store(false);
  loop_.emplace(clock_, period_, clock_.now() + period_);  // before the thread: readers see it
  thread_.start(setup, [this] {
    // On the simulated clock the sampler is a lock-step participant: the simulator waits for
    // each of its cycles before it advances time.
    std::optional<rt::SimClock::Registration> reg;
    if (auto* sim = dynamic_cast<rt::SimClock*>(&clock_)) reg.emplace(sim->register_thread());
    loop_->run(stop_, [this] { cycle(); });
  });
  return thread_.report();
}

void SamplerThread::stop() {
  stop_.store(true, std::memory_order_release);
  thread_.join();
}

void SamplerThread::cycle() noexcept {
  const WrenchSample& s = sampler_.step(loop_->cycle_start());
  CycleFacts facts;
  facts.over_force_limit = s.has(sample_flag::kOverForceLimit);
  if (facts.over_force_limit) facts.largest_component = s.wrench().cwiseAbs().maxCoeff();
  facts.sensor_fault = s.has(sample_flag::kSensorFault);
  facts.sample_flags = s.flags;
  if (alter_ != nullptr) {
    facts.alter_fault = alter_->fault();
    // After the fault flag: the scheduler publishes the fault's kind before the flag.
    facts.abort_code = alter_->fault_abort_code();
    facts.near_miss_streak = alter_->near_miss_fault();
  }
  const SafeStateDemand demand = evaluate_cycle(safety_, facts, loop_->cycle_start());
  if (alter_ != nullptr) {
    alter_->set_safe_state(demand.zero_increments);
    alter_->set_hold_after_step(demand.hold_after_step);
  }
  const std::uint32_t reset = peak_reset_.load(std::memory_order_acquire);
  double peak = peak_.load(std::memory_order_relaxed);
  if (reset != peak_reset_seen_) {
    peak_reset_seen_ = reset;
    peak = 0;
  }
  if (!s.has(sample_flag::kUntrusted)) {
    const double f = s.wrench().norm();
    if (f > peak) peak = f;
  }
  peak_.store(peak, std::memory_order_release);
}

}  // namespace rac::cell
