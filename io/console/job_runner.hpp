#pragma once
// Long-running console commands ("insert", "campaign FILE"): the handler must not block the
// console server's thread, so it hands the work to a JobRunner and replies at once:
//
//   registry.add({.name = "insert", ..., .handler = [&](const CommandCall&) {
//     return start_job(jobs, "insert", [&](std::stop_token stop) { return run_insertion(stop); });
//   }});
//
// start_job() replies "OK started insert" or "ERR busy <topic> is running". When the work
// returns, the runner publishes "EVENT <topic> done <returned text>"; when it throws,
// "EVENT <topic> failed <what()>". Wire `publish` to ConsoleServer::publish_event.
//
// Threads: one job at a time, on a thread of its own (plain, non-RT). try_start()/running()/
// request_stop() may be called from any non-RT thread. The work should poll its stop_token
// (request_stop(), the destructor) to end early. Allocates; not for RT threads.
#include <atomic>
#include <functional>
#include <mutex>
#include <stop_token>
#include <string>
#include <string_view>
#include <thread>

#include "io/console/line_protocol.hpp"

namespace rac::console {

class JobRunner {
 public:
  using Publish = std::function<void(std::string_view topic, std::string_view text)>;
  using Work = std::function<std::string(std::stop_token)>;

  explicit JobRunner(Publish publish);
  JobRunner(const JobRunner&) = delete;
  JobRunner& operator=(const JobRunner&) = delete;
  /// Requests stop and waits for the running job to return (blocks as long as it takes to see
  /// its stop_token).
  ~JobRunner();

  /// Start `work` under `topic` unless a job is running. @return false when busy.
  [[nodiscard]] bool try_start(std::string topic, Work work);
  /// True from a successful try_start() until the work has returned and its event is published.
  [[nodiscard]] bool running() const noexcept { return running_.load(std::memory_order_acquire); }
  /// The running job's topic; empty when idle.
  [[nodiscard]] std::string running_topic() const;
  /// Ask the running job to stop (its stop_token turns true). No-op when idle.
  void request_stop() noexcept;

 private:
  Publish publish_;
  mutable std::mutex mutex_;  // guards thread_ and topic_ (never held while the work runs)
  std::string topic_;
  std::jthread thread_;
  std::atomic<bool> running_{false};
};

/// The handler's side: "OK started <topic>" or "ERR busy <running topic> is running".
/// The running flag drops just before the job's event is published, so a client that saw the
/// event can start the next job at once.
[[nodiscard]] Reply start_job(JobRunner& jobs, std::string topic, JobRunner::Work work);

}  // namespace rac::console
