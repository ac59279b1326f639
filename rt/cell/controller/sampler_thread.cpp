#include "rt/cell/controller/sampler_thread.hpp"

#include "rt/core/sim_clock.hpp"

namespace rac::cell {
namespace {
// Operator stop holds the procedure between steps; it does not cut the increment in flight.
constexpr std::uint32_t kHoldOnly = 1u << static_cast<unsigned>(SafetyCause::kOperatorStop);
}  // namespace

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

void SamplerThread::trip_alter_fault(rt::Nanos now) noexcept {
  // Each kind of ALTER fault is its own cause: VAL's e-stop needs the operator, a near-miss
  // streak is the host's lateness, any other abort (or silence, a broken line) the link's.
  const std::uint8_t code = alter_->fault_abort_code();
  SafetyCause cause = SafetyCause::kAlterAbort;
  if (code == static_cast<std::uint8_t>(val::AbortCode::kEStop)) {
    cause = SafetyCause::kValEStop;
  } else if (code == 0 && alter_->near_miss_fault()) {
    cause = SafetyCause::kAlterNearMisses;
  }
  if (!safety_.active(cause)) safety_.trip(cause, now, code);
}

void SamplerThread::cycle() noexcept {
  const WrenchSample& s = sampler_.step(loop_->cycle_start());
  const rt::Nanos now = loop_->cycle_start();
  if (s.has(sample_flag::kOverForceLimit)) {
    safety_.trip(SafetyCause::kForceLimit, now, s.wrench().cwiseAbs().maxCoeff());
  }
  if (s.has(sample_flag::kSensorFault)) safety_.trip(SafetyCause::kSensorFault, now, s.flags);
  if (alter_ != nullptr) {
    if (alter_->fault()) trip_alter_fault(now);
    alter_->set_safe_state((safety_.active_mask() & ~kHoldOnly) != 0);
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
