#pragma once
// The lock-step simulated clock, shared between processes through POSIX shared memory.
//
// Design: the master (the cell simulator) owns the segment and is the only writer of `now`.
// Each thread that paces itself on the clock registers a participant slot. When a registered
// thread calls sleep_until(t) it writes t into its slot and waits on a futex. The master only
// advances time once every registered slot waits for a time strictly in the future, so no
// participant ever misses a tick and a campaign gives the same result however loaded the
// machine is. Threads that merely read the time, or that block on I/O instead (the ALTER
// thread blocks on the serial line, whose other end the master drives), need no slot.
//
// Participants due at the same instant run in the order of their rank (lower first; a rank
// runs once every lower one sleeps again): a consumer (the NNC worker, rank 1) then always
// sees what a producer (the sampler, rank 0) published at that instant, instead of winning or
// losing a race that depends on the machine's load.
//
// All waits use FUTEX_WAIT on shared (not private) words so they work across processes.
#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

#include "rt/core/clock.hpp"
#include "rt/core/shared_memory.hpp"

namespace rac::rt {

namespace sim_clock_detail {
constexpr std::uint32_t kMagic = 0x52414344;  // "RACD" (RACC had no master_pid)
constexpr int kMaxParticipants = 32;
constexpr Nanos kRunning = -1;  // a slot whose thread is running (not waiting)

struct Slot {
  std::atomic<std::uint32_t> in_use;
  std::atomic<std::int32_t> pid;
  std::atomic<std::int32_t> rank;
  std::atomic<Nanos> wake_at;
};

struct Shared {
  std::uint32_t magic;
  std::atomic<Nanos> now;
  std::atomic<std::uint32_t> tick;     // futex: bumped on every advance and on shutdown
  std::atomic<std::uint32_t> waiters;  // futex: bumped when a participant starts waiting
  std::atomic<std::uint32_t> shutdown;
  std::atomic<std::int32_t> released_rank;  // participants up to this rank may run at `now`
  std::atomic<std::int32_t> master_pid;     // the process that advances `now` (create())
  Slot slots[kMaxParticipants];
};
}  // namespace sim_clock_detail

/// A participant's view of the simulated clock (open by name), also usable by the master.
class SimClock final : public Clock {
 public:
  /// Master side: creates the segment at time 0. @throw SharedMemoryError
  static SimClock create(const std::string& name);
  /// Participant side: opens an existing segment. @throw SharedMemoryError (also on bad magic)
  static SimClock open(const std::string& name);

  SimClock(SimClock&&) noexcept;
  SimClock& operator=(SimClock&&) = delete;
  ~SimClock() override;

  [[nodiscard]] Nanos now() const noexcept override;
  /// Registered threads are counted by the master; unregistered ones just wait. Returns false
  /// once the master shut the clock down, or once its process is gone: a sleeper that heard
  /// no tick for 100 ms of real time asks the master's process (rt/core/process_liveness.hpp;
  /// a slow master is waited for, a dead one shuts the clock down for every waiter).
  bool sleep_until(Nanos deadline) noexcept override;
  [[nodiscard]] ClockKind kind() const noexcept override { return ClockKind::kSim; }
  [[nodiscard]] const std::string& name() const noexcept { return mapping_.name(); }

  /// RAII registration of the calling thread as a participant. Not RT (setup only).
  class Registration {
   public:
    Registration(Registration&& other) noexcept;
    Registration(const Registration&) = delete;
    Registration& operator=(const Registration&) = delete;
    Registration& operator=(Registration&&) = delete;
    ~Registration();

   private:
    friend class SimClock;
    Registration(sim_clock_detail::Shared* shared, int slot) noexcept;
    sim_clock_detail::Shared* shared_;
    int slot_;
  };
  /// @param rank order among participants due at the same instant (lower runs first)
  /// @throw std::runtime_error when all slots are taken or the thread is already registered.
  [[nodiscard]] Registration register_thread(int rank = 0);
  /// Whether the calling thread holds a participant slot on this clock.
  [[nodiscard]] bool registered_here() const noexcept;

  /// A participant's slot lent by one thread to another (the NNC worker runs a campaign's
  /// insertion on the campaign thread's slot while that thread waits for it off the clock).
  /// The slot says "running" throughout the hand-over, so the master sees the one participant
  /// it always saw: the lender's wait neither holds simulated time still nor lets it move,
  /// and the borrower's sleeps are the lender's. Not RT (a few thread-local writes).
  struct SlotLoan {
    int slot = -1;
  };
  /// Lender, while registered and running: the slot is no longer the calling thread's (it
  /// must not sleep on the clock until take_back_slot). nullopt when it is not registered.
  [[nodiscard]] std::optional<SlotLoan> lend_slot() noexcept;
  /// Borrower: the lent slot is the calling thread's until return_slot (its sleeps count).
  /// @throw std::runtime_error when the calling thread is registered already.
  void borrow_slot(SlotLoan loan);
  /// Borrower, while running: gives the slot back (the lender takes it with take_back_slot).
  void return_slot() noexcept;
  /// Lender, once the borrower returned it: the slot is the calling thread's again.
  void take_back_slot(SlotLoan loan) noexcept;

  // ---- master side (one thread of the simulator) ----

  /// Waits (in real time, up to `real_timeout`) until every registered participant sleeps
  /// until a time after now(). @return false on timeout (a participant is stuck or dead).
  bool wait_until_quiescent(Nanos real_timeout) noexcept;
  /// Sets now() to `t` (t >= now) and wakes every waiter of the lowest rank. Call after
  /// wait_until_quiescent().
  void advance_to(Nanos t) noexcept;
  /// Lets the next rank of participants due now run, if one is held back. Call after
  /// wait_until_quiescent(). @return false when none is held (the instant is done).
  bool release_next_rank() noexcept;
  /// Earliest wake-up time among waiting participants, if any.
  [[nodiscard]] std::optional<Nanos> earliest_wake() const noexcept;
  /// Number of registered participants.
  [[nodiscard]] int participants() const noexcept;
  /// Releases every waiter for good: their sleep_until returns false.
  void shut_down() noexcept;
  [[nodiscard]] bool is_shut_down() const noexcept;

 private:
  explicit SimClock(Mapping mapping) noexcept;
  sim_clock_detail::Shared* shared() const noexcept {
    return static_cast<sim_clock_detail::Shared*>(mapping_.data());
  }
  Mapping mapping_;
};

}  // namespace rac::rt
