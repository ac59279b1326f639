#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "io/console/job_runner.hpp"

namespace rac::console {
namespace {

// Collects published events; next() waits for one (the deadline only guards a hang).
class Events {
 public:
  JobRunner::Publish sink() {
    return [this](std::string_view topic, std::string_view text) {
      std::lock_guard lock(mutex_);
      seen_.push_back(std::string(topic) + " " + std::string(text));
      changed_.notify_all();
    };
  }
  std::string next() {
    std::unique_lock lock(mutex_);
    if (!changed_.wait_for(lock, std::chrono::seconds(20),
                           [this] { return taken_ < seen_.size(); })) {
      return "<none>";
    }
    return seen_[taken_++];
  }

 private:
  std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<std::string> seen_;
  std::size_t taken_ = 0;
};

TEST(JobRunner, PublishesWhatTheWorkReturns) {
  Events events;
  JobRunner jobs(events.sink());
  EXPECT_EQ(format_reply(start_job(
                jobs, "insert", [](const std::stop_token&) { return std::string("ok depth=12"); })),
            "OK started insert");
  EXPECT_EQ(events.next(), "insert done ok depth=12");
  EXPECT_FALSE(jobs.running());
  EXPECT_EQ(jobs.running_topic(), "");
}

TEST(JobRunner, PublishesAFailureWhenTheWorkThrows) {
  Events events;
  JobRunner jobs(events.sink());
  ASSERT_TRUE(jobs.try_start("kb", [](const std::stop_token&) -> std::string {
    throw std::runtime_error("kb.ekb: line 3: bad vigilance");
  }));
  EXPECT_EQ(events.next(), "kb failed kb.ekb: line 3: bad vigilance");
}

TEST(JobRunner, RunsOneJobAtATimeAndStopsOnRequest) {
  Events events;
  JobRunner jobs(events.sink());
  std::mutex mutex;
  std::condition_variable_any never;
  ASSERT_TRUE(jobs.try_start("campaign", [&](const std::stop_token& stop) {
    std::unique_lock lock(mutex);
    never.wait(lock, stop, [] { return false; });
    return std::string(stop.stop_requested() ? "stopped" : "ran out");
  }));
  EXPECT_TRUE(jobs.running());
  EXPECT_EQ(jobs.running_topic(), "campaign");
  EXPECT_EQ(
      format_reply(start_job(jobs, "insert", [](const std::stop_token&) { return std::string(); })),
      "ERR busy campaign is running");
  jobs.request_stop();
  EXPECT_EQ(events.next(), "campaign done stopped");
  EXPECT_TRUE(jobs.try_start("insert", [](const std::stop_token&) { return std::string("next"); }));
  EXPECT_EQ(events.next(), "insert done next");
}

TEST(JobRunner, DestructorStopsARunningJob) {
  Events events;
  {
    JobRunner jobs(events.sink());
    ASSERT_TRUE(jobs.try_start("campaign", [](const std::stop_token& stop) {
      std::mutex mutex;
      std::condition_variable_any never;
      std::unique_lock lock(mutex);
      never.wait(lock, stop, [] { return false; });
      return std::string("stopped");
    }));
  }
  EXPECT_EQ(events.next(), "campaign done stopped");
}

}  // namespace
}  // namespace rac::console
