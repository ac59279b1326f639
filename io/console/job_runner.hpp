#pragma once
// Long-running console commands ("insert", "campaign FILE"): the handler must not block the
// console server's thread, so it hands the work to a JobRunner and replies at once:
//
//   registry.add({.name = "insert", ..., .handler = [&](const CommandCall&) {
//     return start_job(jobs, "insert", [&](std::stop_token stop) { return run_insertion(stop); },
//                      JobWait::kQueue);
//   }});
//
// start_job() replies "OK started insert", or, when another job runs:
//  - JobWait::kRefuse: "ERR busy <running topic> is running" (for clients that ask not to wait);
//  - JobWait::kQueue: "OK queued insert (N ahead)", and the job runs when those before it
//    have ended (first in, first out), or "ERR busy" when kMaxWaiting jobs wait already.
// When the work returns, the runner publishes "EVENT <topic> done <returned text>"; when it
// throws JobFailed (the job ran, and its outcome is a failure, e.g. an insertion that hit the
// force limit) or any other exception, "EVENT <topic> failed <what()>"; a waiting job dropped by
// cancel_waiting() gets "EVENT <topic> cancelled <why>". So the word after the topic of a job's
// end event is always one of done|failed|cancelled (rac-console's exit status reads it).
// Wire `publish` to ConsoleServer::publish_event.
//
// Threads: one job at a time, on one worker thread (plain, non-RT) that the runner owns.
// Every public method may be called from any non-RT thread. The work should poll its
// stop_token (request_stop(), the destructor) to end early. Allocates; not for RT threads.
#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <stop_token>
#include <string>
#include <string_view>
#include <thread>
#include <vector>

#include "io/console/line_protocol.hpp"

namespace rac::console {

/// Thrown by a job's work when the job ran and did not succeed: published as "failed <what()>".
class JobFailed : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// What a client wants when another job runs: its job waits in the queue, or it is refused.
enum class JobWait : std::uint8_t { kRefuse, kQueue };

class JobRunner {
 public:
  using Publish = std::function<void(std::string_view topic, std::string_view text)>;
  using Work = std::function<std::string(std::stop_token)>;
  /// Jobs that may wait behind the running one. Eight is more than a script queues on purpose
  /// (an insertion, a save, another insertion) and small enough that a runaway script is told
  /// "busy" before it has queued an hour of motion.
  static constexpr std::size_t kMaxWaiting = 8;

  enum class Admit : std::uint8_t { kStarted, kQueued, kBusy, kQueueFull };
  struct Admission {
    Admit admit = Admit::kBusy;
    std::size_t ahead = 0;  ///< kQueued: jobs before this one (the running one included)
    std::string running;    ///< the running job's topic when it was not started
  };

  explicit JobRunner(Publish publish);
  JobRunner(const JobRunner&) = delete;
  JobRunner& operator=(const JobRunner&) = delete;
  /// Cancels the waiting jobs, requests stop and waits for the running job to return (blocks as
  /// long as it takes to see its stop_token).
  ~JobRunner();

  /// Start `work` under `topic` now, or queue it (kQueue) behind the running job.
  [[nodiscard]] Admission submit(std::string topic, Work work, JobWait wait);
  /// Start `work` under `topic` unless a job is running. @return false when busy.
  [[nodiscard]] bool try_start(std::string topic, Work work) {
    return submit(std::move(topic), std::move(work), JobWait::kRefuse).admit == Admit::kStarted;
  }
  /// True from a successful submit until the last job has returned and its event is published.
  [[nodiscard]] bool running() const noexcept { return running_.load(std::memory_order_acquire); }
  /// The running job's topic; empty when idle.
  [[nodiscard]] std::string running_topic() const;
  /// The waiting jobs' topics, first to run first.
  [[nodiscard]] std::vector<std::string> waiting_topics() const;
  /// Ask the running job to stop (its stop_token turns true). No-op when idle. Waiting jobs
  /// are not touched (see cancel_waiting()).
  void request_stop() noexcept;
  /// Drop every waiting job, publishing "<topic> cancelled <why>" for each. @return how many.
  std::size_t cancel_waiting(std::string_view why);
  /// Publish an event through the runner's hook (a job's progress). Any thread.
  void publish(std::string_view topic, std::string_view text) const;

 private:
  struct Job {
    std::string topic;
    Work work;
  };
  void worker_loop(const std::stop_token& stop);
  void run(Job& job);

  Publish publish_;
  mutable std::mutex mutex_;  // guards the members below (never held while a job's work runs)
  std::condition_variable_any wake_;
  std::optional<Job> next_;    // started, not yet taken by the worker
  std::deque<Job> waiting_;    // queued behind the running job
  std::string topic_;          // the running job's
  std::stop_source job_stop_;  // the running job's stop
  std::atomic<bool> running_{false};
  std::jthread worker_;  // last: started after every member it reads exists
};

/// The handler's side: "OK started <topic>", "OK queued <topic> (N ahead)", or "ERR busy ...".
/// The running flag drops just before the last job's event is published, so a client that saw
/// the event can start the next job at once.
[[nodiscard]] Reply start_job(JobRunner& jobs, std::string topic, JobRunner::Work work,
                              JobWait wait = JobWait::kRefuse);

}  // namespace rac::console
