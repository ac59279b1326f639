#pragma once
// The NNC worker (ARCHITECTURE.md): the pinned thread that runs the insertions. The console's
// and the campaigns' control threads hand it one insertion at a time and wait for its report;
// they never run the NNC themselves.
//
//   requester ──SpscChannel<Request>──▶ [rac-nnc] runs the job ──SpscChannel<Result>──▶ requester
//
// Each channel has a counting semaphore beside it: the side that waits (the worker for a
// request, the requester for its result) blocks on the semaphore, a futex, and is woken by the
// push, never by polling. The channels are rt/core's SpscChannel (capacity reserved at start,
// never allocates, never blocks the pusher); std::counting_semaphore allocates nothing and is
// an atomic that ThreadSanitizer sees, where moodycamel's BlockingReaderWriterQueue hands over
// through fences GCC's TSan cannot model. After start-up the queue path allocates nothing (the
// job itself may: an insertion writes traces and reports; the worker is not hard real-time).
//
// Results come back in the order of the requests. A job's exception travels back as an
// exception_ptr and is rethrown on the requester with its own type and text.
//
// On the simulated lock-step clock (rt/core/sim_clock.hpp) a requester that is a participant
// lends its slot with the request and takes it back with the result: the worker's sleeps are
// the requester's, at the same rank, and the requester's wait holds no simulated time still,
// so a campaign comes out exactly as when the insertion ran on the campaign's thread. A
// requester that is no participant lends nothing; the job joins the lock-step itself if it
// must (CellController::join_lockstep).
//
// Threads: submit(), collect() and run() from one requester thread at a time (the control
// thread; run() refuses a second one with an error). A lock-step participant has one request
// in flight at a time (its slot is out with it). stop() from the owner, once no thread will
// submit any more. report() from any thread after construction.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <exception>
#include <functional>
#include <optional>
#include <semaphore>
#include <stdexcept>

#include "rt/cell/config/rac_config.hpp"
#include "rt/cell/insertion/insertion_plan.hpp"
#include "rt/cell/insertion/insertion_report.hpp"
#include "rt/core/realtime_thread.hpp"
#include "rt/core/sim_clock.hpp"
#include "rt/core/spsc_channel.hpp"

namespace rac::cell {

/// A request the worker could not take or run: the queue is full, another requester is
/// waiting, or the worker stopped before it came to it.
class NncWorkerError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class NncWorker {
 public:
  /// What the worker runs for a request: one insertion (the controller's insert_now).
  using Job = std::function<InsertionReport(const InsertionPlan& plan, int index)>;
  /// How many requests may wait for the worker at once (the controller has one in flight).
  static constexpr std::size_t kQueueDepth = 4;

  /// Starts the thread with `setup` (name, CPU, SCHED_FIFO priority; without the privilege it
  /// runs under normal scheduling, report() says why and rt::rt_fallback_active() is set).
  /// `lockstep`: the simulated clock whose participants may lend their slot (nullptr: none).
  NncWorker(const rt::ThreadSetup& setup, rt::SimClock* lockstep, Job job);
  NncWorker(const NncWorker&) = delete;
  NncWorker& operator=(const NncWorker&) = delete;
  ~NncWorker();

  /// Hands insertion `index` of `plan` to the worker and waits for its report (or rethrows
  /// its exception). `plan` is read on the worker while this waits.
  /// @throw NncWorkerError when another requester is waiting or the worker has stopped.
  InsertionReport run(const InsertionPlan& plan, int index);

  /// The two halves of run(), for a requester with several requests in flight: submit queues
  /// one (`plan` must outlive its collect), collect waits for the oldest one's result.
  /// @throw NncWorkerError when the queue is full, the worker has stopped or the caller's
  ///        lock-step slot is out with an earlier request (submit); when nothing was
  ///        submitted (collect).
  void submit(const InsertionPlan& plan, int index);
  InsertionReport collect();

  /// Asks the worker to end without waiting: the running job finishes, every request still
  /// queued is answered with an NncWorkerError ("stopped before insertion N"), and later
  /// submits are refused. Any thread.
  void request_stop() noexcept;
  /// request_stop(), then joins the thread (after the running job). Idempotent.
  void stop();

  /// What the thread got (name, CPU, policy, priority), for status and reports.
  [[nodiscard]] const rt::SetupReport& report() const noexcept { return thread_.report(); }

 private:
  struct Request {
    const InsertionPlan* plan = nullptr;
    int index = 0;
    std::optional<rt::SimClock::SlotLoan> loan;  // the requester's lock-step slot
  };
  struct Result {
    InsertionReport report;
    std::exception_ptr error;
    std::optional<rt::SimClock::SlotLoan> loan;
  };

  void loop();
  [[nodiscard]] Result execute(const Request& request) const;

  rt::SimClock* lockstep_;
  Job job_;
  rt::SpscChannel<Request> requests_{kQueueDepth};
  rt::SpscChannel<Result> results_{kQueueDepth};
  std::counting_semaphore<> request_ready_{0};
  std::counting_semaphore<> result_ready_{0};
  std::size_t in_flight_ = 0;           // requester side: submitted, not collected
  bool loan_out_ = false;               // requester side: its slot is out with a request
  std::atomic<bool> requester_{false};  // a run() is between its submit and its collect
  std::atomic<bool> stopped_{false};
  rt::RtThread thread_;
};

/// The worker's thread from rac.toml's [threads] nnc_cpu / nnc_priority ("rac-nnc"). On the
/// lock-step simulated clock nothing is hard real-time (as for the sampler and the ALTER
/// thread): normal scheduling, so a campaign never starves the simulator of a core.
[[nodiscard]] rt::ThreadSetup nnc_worker_setup(const ThreadsConfig& threads, bool lockstep_sim);

}  // namespace rac::cell
