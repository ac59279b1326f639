#include "rt/cell/sampler/sampler_loop.hpp"

#include <exception>
#include <stdexcept>

#include "rt/core/sim_clock.hpp"

namespace rac::cell {

void SamplerLoop::start(Sampler& sampler, rt::Clock& clock, const SamplerLoopSetup& setup) {
  stop();
  stop_.store(false);
  ready_.store(false);
  auto* sim = clock.kind() == rt::ClockKind::kSim ? dynamic_cast<rt::SimClock*>(&clock) : nullptr;
  std::exception_ptr failure;
  std::atomic<bool> registered{false};
  thread_.start(setup.thread, [&, sim, period = setup.period] {
    std::optional<rt::SimClock::Registration> registration;
    try {
      if (sim != nullptr) registration.emplace(sim->register_thread());
    } catch (...) {
      failure = std::current_exception();
      registered.store(true, std::memory_order_release);
      return;
    }
    loop_.emplace(clock, period);
    ready_.store(true, std::memory_order_release);
    registered.store(true, std::memory_order_release);
    while (!stop_.load(std::memory_order_acquire) && loop_->wait_for_next_cycle()) {
      (void)sampler.step(loop_->cycle_start());
      loop_->end_cycle();
    }
  });
  while (!registered.load(std::memory_order_acquire)) std::this_thread::yield();
  if (failure) {
    thread_.join();
    std::rethrow_exception(failure);
  }
}

void SamplerLoop::stop() {
  stop_.store(true, std::memory_order_release);
  thread_.join();
}

}  // namespace rac::cell
