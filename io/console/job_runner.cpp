#include "io/console/job_runner.hpp"

#include <exception>
#include <utility>

namespace rac::console {

JobRunner::JobRunner(Publish publish)
    : publish_(std::move(publish)),
      worker_([this](const std::stop_token& stop) { worker_loop(stop); }) {}

JobRunner::~JobRunner() {
  (void)cancel_waiting("the console is shutting down");
  request_stop();
  worker_.request_stop();
  wake_.notify_all();
  // worker_'s destructor joins.
}

JobRunner::Admission JobRunner::submit(std::string topic, Work work, JobWait wait) {
  std::lock_guard lock(mutex_);
  if (running_.load(std::memory_order_acquire)) {
    const std::string running = topic_.empty() ? "another job" : topic_;
    if (wait == JobWait::kRefuse) return {Admit::kBusy, 0, running};
    if (waiting_.size() >= kMaxWaiting) return {Admit::kQueueFull, waiting_.size(), running};
    waiting_.push_back({std::move(topic), std::move(work)});
    return {Admit::kQueued, waiting_.size(), running};  // the running job and those before it
  }
  running_.store(true, std::memory_order_release);
  topic_ = topic;
  next_ = Job{std::move(topic), std::move(work)};
  job_stop_ = std::stop_source();  // a stop requested from here on reaches this job
  wake_.notify_all();
  return {Admit::kStarted, 0, {}};
}

void JobRunner::worker_loop(const std::stop_token& stop) {
  std::unique_lock lock(mutex_);
  for (;;) {
    // A started job always runs (its stop_token may already be set) and publishes its end.
    (void)wake_.wait(lock, stop, [this] { return next_.has_value(); });
    if (!next_) break;  // stopping, and nothing started
    Job job = std::move(*next_);
    next_.reset();
    topic_ = job.topic;
    lock.unlock();
    run(job);
    lock.lock();
  }
}

void JobRunner::run(Job& job) {
  std::stop_token stop;
  {
    std::lock_guard lock(mutex_);
    stop = job_stop_.get_token();
  }
  std::string outcome;
  try {
    outcome = "done " + job.work(stop);
  } catch (const std::exception& e) {
    outcome = std::string("failed ") + e.what();
  } catch (...) {
    outcome = "failed (unknown exception)";
  }
  {
    std::lock_guard lock(mutex_);
    if (waiting_.empty()) {
      running_.store(false, std::memory_order_release);
      topic_.clear();
    } else {  // the next one starts: no gap in which the runner looks idle
      next_ = std::move(waiting_.front());
      waiting_.pop_front();
      topic_ = next_->topic;
      job_stop_ = std::stop_source();
    }
  }
  if (publish_) publish_(job.topic, outcome);
}

std::string JobRunner::running_topic() const {
  std::lock_guard lock(mutex_);
  return running() ? topic_ : std::string();
}

std::vector<std::string> JobRunner::waiting_topics() const {
  std::lock_guard lock(mutex_);
  std::vector<std::string> topics;
  for (const auto& job : waiting_) topics.push_back(job.topic);
  return topics;
}

void JobRunner::request_stop() noexcept {
  std::lock_guard lock(mutex_);
  job_stop_.request_stop();
}

std::size_t JobRunner::cancel_waiting(std::string_view why) {
  std::deque<Job> dropped;
  {
    std::lock_guard lock(mutex_);
    dropped.swap(waiting_);
  }
  for (const auto& job : dropped) publish(job.topic, "cancelled " + std::string(why));
  return dropped.size();
}

void JobRunner::publish(std::string_view topic, std::string_view text) const {
  if (publish_) publish_(topic, text);
}

Reply start_job(JobRunner& jobs, std::string topic, JobRunner::Work work, JobWait wait) {
  std::string name = topic;
  const auto a = jobs.submit(std::move(topic), std::move(work), wait);
  switch (a.admit) {
    case JobRunner::Admit::kStarted:
      return Reply::success("started " + name);
    case JobRunner::Admit::kQueued:
      return Reply::success("queued " + name + " (" + std::to_string(a.ahead) + " ahead; " +
                            a.running + " is running)");
    case JobRunner::Admit::kQueueFull:
      return Reply::error(ErrorCode::kBusy, a.running + " is running and " +
                                                std::to_string(a.ahead) +
                                                " jobs wait (the queue's limit)");
    case JobRunner::Admit::kBusy:
      break;
  }
  return Reply::error(ErrorCode::kBusy, a.running + " is running");
}

}  // namespace rac::console
