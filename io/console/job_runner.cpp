#include "io/console/job_runner.hpp"

#include <exception>
#include <utility>

namespace rac::console {

JobRunner::JobRunner(Publish publish) : publish_(std::move(publish)) {}

JobRunner::~JobRunner() {
  std::jthread finishing;
  {
    std::lock_guard lock(mutex_);
    finishing = std::move(thread_);
  }
  // jthread's destructor requests stop and joins.
}

bool JobRunner::try_start(std::string topic, Work work) {
  std::lock_guard lock(mutex_);
  if (running_.load(std::memory_order_acquire)) return false;
  if (thread_.joinable()) thread_.join();  // the previous job has already returned
  running_.store(true, std::memory_order_release);
  topic_ = topic;
  thread_ =
      std::jthread([this, topic = std::move(topic), work = std::move(work)](std::stop_token stop) {
        std::string outcome;
        try {
          outcome = "done " + work(std::move(stop));
        } catch (const std::exception& e) {
          outcome = std::string("failed ") + e.what();
        } catch (...) {
          outcome = "failed (unknown exception)";
        }
        running_.store(false, std::memory_order_release);
        if (publish_) publish_(topic, outcome);
      });
  return true;
}

std::string JobRunner::running_topic() const {
  std::lock_guard lock(mutex_);
  return running() ? topic_ : std::string();
}

void JobRunner::request_stop() noexcept {
  std::lock_guard lock(mutex_);
  if (thread_.joinable()) thread_.request_stop();
}

Reply start_job(JobRunner& jobs, std::string topic, JobRunner::Work work) {
  std::string name = topic;
  if (!jobs.try_start(std::move(topic), std::move(work))) {
    const std::string other = jobs.running_topic();
    return Reply::error(ErrorCode::kBusy, (other.empty() ? "another job" : other) + " is running");
  }
  return Reply::success("started " + name);
}

}  // namespace rac::console
