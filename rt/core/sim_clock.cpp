#include "rt/core/sim_clock.hpp"

#include <unistd.h>

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "rt/core/futex.hpp"
#include "rt/core/process_liveness.hpp"

namespace rac::rt {

using sim_clock_detail::kMagic;
using sim_clock_detail::kMaxParticipants;
using sim_clock_detail::kRunning;
using sim_clock_detail::Shared;

namespace {
// The calling thread's registration (one clock per thread at most).
thread_local Shared* tl_shared = nullptr;
thread_local int tl_slot = -1;
// A wait on the tick futex is re-checked at this real-time interval, so a shut-down flag
// written by a crashed master's successor is never missed for long.
constexpr Nanos kRecheck = 100 * kNanosPerMilli;
}  // namespace

SimClock::SimClock(Mapping mapping) noexcept : mapping_(std::move(mapping)) {}
SimClock::SimClock(SimClock&& other) noexcept : Clock(), mapping_(std::move(other.mapping_)) {}
SimClock::~SimClock() = default;

SimClock SimClock::create(const std::string& name) {
  Mapping m = Mapping::create_shm(name, sizeof(Shared));
  auto* s = new (m.data()) Shared{};
  s->now.store(0);
  s->master_pid.store(static_cast<std::int32_t>(::getpid()));
  s->magic = kMagic;
  return SimClock(std::move(m));
}

SimClock SimClock::open(const std::string& name) {
  Mapping m = Mapping::open_shm(name, sizeof(Shared));
  if (static_cast<Shared*>(m.data())->magic != kMagic) {
    throw SharedMemoryError("shm " + name + " is not a RAC simulated clock (bad magic)");
  }
  return SimClock(std::move(m));
}

Nanos SimClock::now() const noexcept { return shared()->now.load(std::memory_order_acquire); }

namespace {
// A slot due now whose rank has not been released yet.
bool held_back(const sim_clock_detail::Slot& slot, Nanos wake, Nanos now, std::int32_t released) {
  return wake != kRunning && wake <= now && slot.rank.load(std::memory_order_acquire) > released;
}
}  // namespace

bool SimClock::sleep_until(Nanos deadline) noexcept {
  Shared* s = shared();
  sim_clock_detail::Slot* slot = (tl_shared == s && tl_slot >= 0) ? &s->slots[tl_slot] : nullptr;
  const std::int32_t rank = slot != nullptr ? slot->rank.load(std::memory_order_relaxed) : 0;
  if (slot != nullptr) {
    slot->wake_at.store(deadline, std::memory_order_release);
    s->waiters.fetch_add(1, std::memory_order_acq_rel);
    futex_wake_all(s->waiters);
  }
  bool alive = true;
  for (;;) {
    const std::uint32_t tick = s->tick.load(std::memory_order_acquire);
    if (s->shutdown.load(std::memory_order_acquire) != 0) {
      alive = false;
      break;
    }
    if (s->now.load(std::memory_order_acquire) >= deadline &&
        rank <= s->released_rank.load(std::memory_order_acquire)) {
      break;
    }
    futex_wait(s->tick, tick, kRecheck);
    // No tick for kRecheck: the master is slow (waited for) or its process is gone (the clock
    // will never move again: shut it down for every waiter, as the master would have).
    if (s->tick.load(std::memory_order_acquire) == tick &&
        !process_alive(s->master_pid.load(std::memory_order_acquire))) {
      s->shutdown.store(1, std::memory_order_release);
      s->tick.fetch_add(1, std::memory_order_acq_rel);
      futex_wake_all(s->tick);
    }
  }
  if (slot != nullptr) slot->wake_at.store(kRunning, std::memory_order_release);
  return alive;
}

SimClock::Registration::Registration(Shared* shared, int slot) noexcept
    : shared_(shared), slot_(slot) {}

SimClock::Registration::Registration(Registration&& other) noexcept
    : shared_(std::exchange(other.shared_, nullptr)), slot_(std::exchange(other.slot_, -1)) {}

SimClock::Registration::~Registration() {
  if (shared_ == nullptr) return;
  // A free slot says "running", so whoever claims it next is not taken for a sleeper.
  shared_->slots[slot_].wake_at.store(kRunning, std::memory_order_release);
  shared_->slots[slot_].in_use.store(0, std::memory_order_release);
  shared_->waiters.fetch_add(1, std::memory_order_acq_rel);
  futex_wake_all(shared_->waiters);
  if (tl_shared == shared_) {
    tl_shared = nullptr;
    tl_slot = -1;
  }
}

SimClock::Registration SimClock::register_thread(int rank) {
  Shared* s = shared();
  if (tl_shared != nullptr) throw std::runtime_error("thread already registered on a SimClock");
  for (int i = 0; i < kMaxParticipants; ++i) {
    std::uint32_t expected = 0;
    auto& slot = s->slots[i];
    // Touch a slot only once it is ours: writing wake_at of a slot another participant holds
    // would mark that sleeper as running and stall the master for good.
    if (slot.in_use.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
      slot.pid.store(static_cast<std::int32_t>(::getpid()), std::memory_order_relaxed);
      slot.rank.store(rank, std::memory_order_relaxed);
      slot.wake_at.store(kRunning, std::memory_order_release);
      tl_shared = s;
      tl_slot = i;
      return Registration(s, i);
    }
  }
  throw std::runtime_error("SimClock " + name() + ": all participant slots are taken");
}

bool SimClock::registered_here() const noexcept { return tl_shared == shared() && tl_slot >= 0; }

// The slot's wake_at is not touched: it says "running" while the lender runs, while the
// borrower runs, and in between (the hand-over is ordered by the borrower's own queue).
std::optional<SimClock::SlotLoan> SimClock::lend_slot() noexcept {
  if (!registered_here()) return std::nullopt;
  const SlotLoan loan{tl_slot};
  tl_shared = nullptr;
  tl_slot = -1;
  return loan;
}

void SimClock::borrow_slot(SlotLoan loan) {
  if (tl_shared != nullptr) throw std::runtime_error("thread already registered on a SimClock");
  tl_shared = shared();
  tl_slot = loan.slot;
}

void SimClock::return_slot() noexcept {
  if (!registered_here()) return;
  tl_shared = nullptr;
  tl_slot = -1;
}

void SimClock::take_back_slot(SlotLoan loan) noexcept {
  tl_shared = shared();
  tl_slot = loan.slot;
}

bool SimClock::wait_until_quiescent(Nanos real_timeout) noexcept {
  Shared* s = shared();
  const Nanos give_up = real_clock().now() + real_timeout;
  for (;;) {
    const std::uint32_t w = s->waiters.load(std::memory_order_acquire);
    const Nanos now = s->now.load(std::memory_order_acquire);
    const std::int32_t released = s->released_rank.load(std::memory_order_acquire);
    bool all_waiting = true;
    for (auto& slot : s->slots) {
      if (slot.in_use.load(std::memory_order_acquire) == 0) continue;
      const Nanos wake = slot.wake_at.load(std::memory_order_acquire);
      if (wake <= now && !held_back(slot, wake, now, released)) {
        all_waiting = false;  // running (kRunning < 0) or woken and not yet back asleep
        break;
      }
    }
    if (all_waiting) return true;
    const Nanos left = give_up - real_clock().now();
    if (left <= 0) return false;
    futex_wait(s->waiters, w, std::min(left, 10 * kNanosPerMilli));
  }
}

void SimClock::advance_to(Nanos t) noexcept {
  Shared* s = shared();
  s->released_rank.store(0, std::memory_order_release);
  if (t > s->now.load(std::memory_order_relaxed)) s->now.store(t, std::memory_order_release);
  s->tick.fetch_add(1, std::memory_order_acq_rel);
  futex_wake_all(s->tick);
}

bool SimClock::release_next_rank() noexcept {
  Shared* s = shared();
  const Nanos now = s->now.load(std::memory_order_acquire);
  const std::int32_t released = s->released_rank.load(std::memory_order_acquire);
  std::optional<std::int32_t> next;
  for (auto& slot : s->slots) {
    if (slot.in_use.load(std::memory_order_acquire) == 0) continue;
    const Nanos wake = slot.wake_at.load(std::memory_order_acquire);
    if (!held_back(slot, wake, now, released)) continue;
    const std::int32_t r = slot.rank.load(std::memory_order_acquire);
    if (!next || r < *next) next = r;
  }
  if (!next) return false;
  s->released_rank.store(*next, std::memory_order_release);
  s->tick.fetch_add(1, std::memory_order_acq_rel);
  futex_wake_all(s->tick);
  return true;
}

std::optional<Nanos> SimClock::earliest_wake() const noexcept {
  std::optional<Nanos> best;
  for (auto& slot : shared()->slots) {
    if (slot.in_use.load(std::memory_order_acquire) == 0) continue;
    const Nanos w = slot.wake_at.load(std::memory_order_acquire);
    if (w != kRunning && (!best || w < *best)) best = w;
  }
  return best;
}

int SimClock::participants() const noexcept {
  int n = 0;
  for (auto& slot : shared()->slots) n += slot.in_use.load(std::memory_order_acquire) != 0;
  return n;
}

void SimClock::shut_down() noexcept {
  Shared* s = shared();
  s->shutdown.store(1, std::memory_order_release);
  s->tick.fetch_add(1, std::memory_order_acq_rel);
  futex_wake_all(s->tick);
}

bool SimClock::is_shut_down() const noexcept {
  return shared()->shutdown.load(std::memory_order_acquire) != 0;
}

}  // namespace rac::rt
