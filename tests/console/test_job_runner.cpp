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

// A job that holds the runner until released (an insertion in progress).
class Gate {
 public:
  JobRunner::Work work(std::string text) {
    return [this, text](const std::stop_token&) {
      std::unique_lock lock(mutex_);
      open_cv_.wait(lock, [this] { return open_; });
      return text;
    };
  }
  void open() {
    std::lock_guard lock(mutex_);
    open_ = true;
    open_cv_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable open_cv_;
  bool open_ = false;
};

TEST(JobRunner, QueuedJobsRunInOrderAfterTheRunningOne) {
  Events events;
  JobRunner jobs(events.sink());
  Gate gate;
  EXPECT_EQ(format_reply(start_job(jobs, "insert", gate.work("first"), JobWait::kQueue)),
            "OK started insert");
  EXPECT_EQ(format_reply(start_job(
                jobs, "kb", [](const std::stop_token&) { return std::string("saved"); },
                JobWait::kQueue)),
            "OK queued kb (1 ahead; insert is running)");
  EXPECT_EQ(format_reply(start_job(
                jobs, "insert", [](const std::stop_token&) { return std::string("second"); },
                JobWait::kQueue)),
            "OK queued insert (2 ahead; insert is running)");
  EXPECT_EQ(jobs.waiting_topics(), (std::vector<std::string>{"kb", "insert"}));
  // A client that asks not to wait is still told busy.
  EXPECT_EQ(
      format_reply(start_job(
          jobs, "bias", [](const std::stop_token&) { return std::string(); }, JobWait::kRefuse)),
      "ERR busy insert is running");
  gate.open();
  EXPECT_EQ(events.next(), "insert done first");
  EXPECT_EQ(events.next(), "kb done saved");
  EXPECT_EQ(events.next(), "insert done second");
  EXPECT_FALSE(jobs.running());
}

TEST(JobRunner, TheQueueIsBoundedAndABusyReplySaysWhy) {
  Events events;
  JobRunner jobs(events.sink());
  Gate gate;
  ASSERT_TRUE(jobs.try_start("campaign", gate.work("done")));
  const auto nothing = [](const std::stop_token&) { return std::string(); };
  for (std::size_t i = 0; i < JobRunner::kMaxWaiting; ++i) {
    EXPECT_TRUE(start_job(jobs, "insert", nothing, JobWait::kQueue).ok) << i;
  }
  EXPECT_EQ(format_reply(start_job(jobs, "insert", nothing, JobWait::kQueue)),
            "ERR busy campaign is running and 8 jobs wait (the queue's limit)");
  EXPECT_EQ(jobs.waiting_topics().size(), JobRunner::kMaxWaiting);
  gate.open();
  EXPECT_EQ(events.next(), "campaign done done");
  for (std::size_t i = 0; i < JobRunner::kMaxWaiting; ++i) EXPECT_EQ(events.next(), "insert done ");
}

TEST(JobRunner, CancellingTheWaitingJobsPublishesEachAndLeavesTheRunningOne) {
  Events events;
  JobRunner jobs(events.sink());
  Gate gate;
  ASSERT_TRUE(jobs.try_start("insert", gate.work("ran")));
  bool ran = false;
  ASSERT_TRUE(start_job(
                  jobs, "campaign",
                  [&ran](const std::stop_token&) {
                    ran = true;
                    return std::string();
                  },
                  JobWait::kQueue)
                  .ok);
  EXPECT_EQ(jobs.cancel_waiting("estop"), 1u);
  EXPECT_EQ(events.next(), "campaign cancelled estop");
  EXPECT_EQ(jobs.running_topic(), "insert");
  gate.open();
  EXPECT_EQ(events.next(), "insert done ran");
  EXPECT_FALSE(ran);
}

TEST(JobRunner, AJobThatRanAndFailedIsPublishedAsFailed) {
  Events events;
  JobRunner jobs(events.sink());
  ASSERT_TRUE(jobs.try_start("insert", [](const std::stop_token&) -> std::string {
    throw JobFailed("insertion 1 result=force_limit");
  }));
  EXPECT_EQ(events.next(), "insert failed insertion 1 result=force_limit");
}

}  // namespace
}  // namespace rac::console
