#include "rt/cell/nnc_worker/nnc_worker.hpp"

#include <string>
#include <utility>

namespace rac::cell {

rt::ThreadSetup nnc_worker_setup(const ThreadsConfig& threads, bool lockstep_sim) {
  return {"rac-nnc", threads.nnc_cpu, lockstep_sim ? 0 : threads.nnc_priority,
          std::size_t{64} * 1024};
}

NncWorker::NncWorker(const rt::ThreadSetup& setup, rt::SimClock* lockstep, Job job)
    : lockstep_(lockstep), job_(std::move(job)) {
  thread_.start(setup, [this] { loop(); });
}

NncWorker::~NncWorker() { stop(); }

void NncWorker::request_stop() noexcept {
  // A wake-up with no request behind it: the worker sees stopped_ and ends.
  if (!stopped_.exchange(true, std::memory_order_acq_rel)) request_ready_.release();
}

void NncWorker::stop() {
  request_stop();
  thread_.join();
}

void NncWorker::loop() {
  for (;;) {
    request_ready_.acquire();
    std::optional<Request> request = requests_.try_pop();
    if (!request) {
      if (stopped_.load(std::memory_order_acquire)) return;
      continue;
    }
    Result result;
    if (stopped_.load(std::memory_order_acquire)) {
      result.error = std::make_exception_ptr(NncWorkerError(
          "the NNC worker stopped before insertion " + std::to_string(request->index)));
      result.loan = request->loan;
    } else {
      result = execute(*request);
    }
    // Never full: at most kQueueDepth requests are in flight (submit).
    (void)results_.try_push(std::move(result));
    result_ready_.release();
  }
}

NncWorker::Result NncWorker::execute(const Request& request) const {
  Result result;
  result.loan = request.loan;
  // The requester's slot is this thread's while the job runs; returned before the result
  // goes out, so the requester can take it back as soon as it sees the result.
  bool borrowed = false;
  try {
    if (request.loan) lockstep_->borrow_slot(*request.loan);
    borrowed = request.loan.has_value();
    result.report = job_(*request.plan, request.index);
  } catch (...) {
    result.error = std::current_exception();
  }
  if (borrowed) lockstep_->return_slot();
  return result;
}

void NncWorker::submit(const InsertionPlan& plan, int index) {
  if (stopped_.load(std::memory_order_acquire)) {
    throw NncWorkerError("the NNC worker has stopped: insertion " + std::to_string(index) +
                         " not run");
  }
  if (in_flight_ >= kQueueDepth) {
    throw NncWorkerError("the NNC worker's queue is full (" + std::to_string(kQueueDepth) +
                         " insertions waiting): insertion " + std::to_string(index) + " not run");
  }
  if (loan_out_) {
    throw NncWorkerError("insertion " + std::to_string(index) +
                         ": a lock-step participant waits for its insertion before it submits "
                         "another (its clock slot is out with the first)");
  }
  Request request{&plan, index, lockstep_ != nullptr ? lockstep_->lend_slot() : std::nullopt};
  loan_out_ = request.loan.has_value();
  (void)requests_.try_push(std::move(request));  // never full: in_flight_ < kQueueDepth
  ++in_flight_;
  request_ready_.release();
}

InsertionReport NncWorker::collect() {
  if (in_flight_ == 0) throw NncWorkerError("collect without a submitted insertion");
  result_ready_.acquire();
  std::optional<Result> result = results_.try_pop();  // there: the release follows the push
  --in_flight_;
  if (result->loan) {
    lockstep_->take_back_slot(*result->loan);
    loan_out_ = false;
  }
  if (result->error) std::rethrow_exception(result->error);
  return std::move(result->report);
}

InsertionReport NncWorker::run(const InsertionPlan& plan, int index) {
  if (requester_.exchange(true, std::memory_order_acq_rel)) {
    throw NncWorkerError("insertion " + std::to_string(index) +
                         " refused: another insertion is running on the NNC worker");
  }
  struct Done {
    std::atomic<bool>& flag;
    ~Done() { flag.store(false, std::memory_order_release); }
  } done{requester_};
  submit(plan, index);
  return collect();
}

}  // namespace rac::cell
