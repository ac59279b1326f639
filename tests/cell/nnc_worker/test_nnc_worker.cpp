// The NNC worker (rt/cell/nnc_worker/nnc_worker.hpp) against real threads and a real
// lock-step clock: where its jobs run, with what scheduling, in what order, how their errors
// come back, how it stops with work in flight, and that its queue path allocates nothing.
// Every wait is on an event (a semaphore or the worker's own result), never a sleep.
#include <gtest/gtest.h>
#include <pthread.h>
#include <sched.h>

#include <atomic>
#include <semaphore>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "rt/cell/nnc_worker/nnc_worker.hpp"
#include "rt/core/shared_memory.hpp"
#include "rt/core/sim_clock.hpp"
#include "tests/support/alloc_counter.hpp"
#include "tests/support/thread_seen.hpp"

namespace rac::cell {
namespace {

using Seen = rac::test::ThreadSeen;
using rac::test::fifo_permitted;
using rac::test::look_at_self;

InsertionReport report_of(int index) {
  InsertionReport r;
  r.index = index;
  r.result = "ok";
  return r;
}

const rt::ThreadSetup kPlain{"rac-nnc-test", -1, 0, 0};

TEST(NncWorker, RunsEachInsertionOnItsOwnThreadNotTheCallers) {
  std::vector<Seen> seen;
  NncWorker worker(kPlain, nullptr, [&](const InsertionPlan& plan, int index) {
    seen.push_back(look_at_self());
    InsertionReport r = report_of(index);
    r.parts = plan.parts;
    return r;
  });
  InsertionPlan plan;
  plan.parts = "circular-chamfered";
  const InsertionReport first = worker.run(plan, 1);
  const InsertionReport second = worker.run(plan, 2);
  EXPECT_EQ(first.index, 1);
  EXPECT_EQ(first.parts, "circular-chamfered") << "the plan reached the worker";
  EXPECT_EQ(second.index, 2);
  ASSERT_EQ(seen.size(), 2u);
  EXPECT_NE(seen[0].id, std::this_thread::get_id());
  EXPECT_EQ(seen[0].id, seen[1].id) << "one worker thread runs every insertion";
  EXPECT_EQ(seen[0].name, "rac-nnc-test");
}

TEST(NncWorker, GetsTheRequestedCpuAndPriorityOrReportsTheFallback) {
  const bool privileged = fifo_permitted();
  Seen seen;
  NncWorker worker({"rac-nnc-fifo", 0, 10, 16 * 1024}, nullptr, [&](const InsertionPlan&, int i) {
    seen = look_at_self();
    return report_of(i);
  });
  (void)worker.run(InsertionPlan{}, 1);
  EXPECT_EQ(seen.name, "rac-nnc-fifo");
  EXPECT_EQ(seen.cpu, 0) << "pinned to nnc_cpu";
  EXPECT_TRUE(worker.report().affinity.ok) << worker.report().to_text();
  if (privileged) {
    EXPECT_TRUE(worker.report().realtime()) << worker.report().to_text();
    EXPECT_EQ(seen.policy, SCHED_FIFO);
    EXPECT_EQ(seen.priority, 10);
  } else {
    // The fallback: the insertion still ran, under normal scheduling, and status can say so.
    EXPECT_FALSE(worker.report().realtime());
    EXPECT_EQ(seen.policy, SCHED_OTHER);
    EXPECT_NE(worker.report().scheduler.reason.find("SCHED_FIFO 10"), std::string::npos)
        << worker.report().to_text();
    EXPECT_TRUE(rt::rt_fallback_active());
  }
  std::printf("SCHED_FIFO %s on this host\n", privileged ? "allowed" : "not allowed");
}

TEST(NncWorker, ResultsComeBackInTheOrderOfTheRequests) {
  std::vector<int> ran;
  NncWorker worker(kPlain, nullptr, [&](const InsertionPlan& plan, int index) {
    ran.push_back(index);
    InsertionReport r = report_of(index);
    r.parts = plan.parts;
    return r;
  });
  std::vector<InsertionPlan> plans(NncWorker::kQueueDepth);
  for (std::size_t i = 0; i < plans.size(); ++i) plans[i].parts = "parts-" + std::to_string(i + 1);
  for (std::size_t i = 0; i < plans.size(); ++i) worker.submit(plans[i], static_cast<int>(i + 1));
  for (std::size_t i = 0; i < plans.size(); ++i) {
    const InsertionReport r = worker.collect();
    EXPECT_EQ(r.index, static_cast<int>(i + 1));
    EXPECT_EQ(r.parts, plans[i].parts);
  }
  EXPECT_EQ(ran, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_THROW((void)worker.collect(), NncWorkerError) << "nothing left to collect";
}

TEST(NncWorker, AFullQueueRefusesTheRequestWithAClearError) {
  std::binary_semaphore go{0};
  NncWorker worker(kPlain, nullptr, [&](const InsertionPlan&, int index) {
    if (index == 1) go.acquire();
    return report_of(index);
  });
  const InsertionPlan plan;
  for (int i = 1; i <= static_cast<int>(NncWorker::kQueueDepth); ++i) worker.submit(plan, i);
  try {
    worker.submit(plan, 99);
    ADD_FAILURE() << "a fifth request was taken";
  } catch (const NncWorkerError& e) {
    EXPECT_NE(std::string(e.what()).find("queue is full"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("insertion 99"), std::string::npos) << e.what();
  }
  go.release();
  for (int i = 1; i <= static_cast<int>(NncWorker::kQueueDepth); ++i) {
    EXPECT_EQ(worker.collect().index, i);
  }
}

TEST(NncWorker, AnExceptionOnTheWorkerReachesTheCallerWithItsTypeAndText) {
  NncWorker worker(kPlain, nullptr, [](const InsertionPlan&, int index) -> InsertionReport {
    if (index == 1) throw std::runtime_error("supervisor line: no reply from cellsim (pid 4242)");
    return report_of(index);
  });
  try {
    (void)worker.run(InsertionPlan{}, 1);
    ADD_FAILURE() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "supervisor line: no reply from cellsim (pid 4242)");
  }
  EXPECT_EQ(worker.run(InsertionPlan{}, 2).index, 2) << "the worker goes on after an error";
}

TEST(NncWorker, ASecondRequesterIsRefusedWhileAnInsertionRuns) {
  std::binary_semaphore started{0}, go{0};
  NncWorker worker(kPlain, nullptr, [&](const InsertionPlan&, int index) {
    started.release();
    go.acquire();
    return report_of(index);
  });
  int first = 0;
  std::thread requester([&] { first = worker.run(InsertionPlan{}, 1).index; });
  started.acquire();
  try {
    (void)worker.run(InsertionPlan{}, 2);
    ADD_FAILURE() << "two requesters at once";
  } catch (const NncWorkerError& e) {
    EXPECT_NE(std::string(e.what()).find("another insertion is running"), std::string::npos)
        << e.what();
  }
  go.release();
  requester.join();
  EXPECT_EQ(first, 1);
}

TEST(NncWorker, StopWithAnInsertionInFlightFinishesItAndRefusesTheQueuedOnes) {
  std::binary_semaphore started{0}, go{0};
  std::vector<int> ran;
  auto worker = std::make_unique<NncWorker>(kPlain, nullptr, [&](const InsertionPlan&, int i) {
    ran.push_back(i);
    started.release();
    go.acquire();
    return report_of(i);
  });
  const InsertionPlan plan;
  worker->submit(plan, 1);
  worker->submit(plan, 2);
  started.acquire();  // insertion 1 runs; 2 waits in the queue
  // stop() cannot end a running insertion (the controller ends it through safety and the
  // clock); it lets it finish and joins.
  worker->request_stop();
  go.release();
  worker->stop();
  EXPECT_EQ(worker->collect().index, 1) << "the insertion in flight completed";
  try {
    (void)worker->collect();
    ADD_FAILURE() << "insertion 2 ran after stop";
  } catch (const NncWorkerError& e) {
    EXPECT_NE(std::string(e.what()).find("stopped before insertion 2"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(ran, std::vector<int>{1});
  EXPECT_THROW(worker->submit(plan, 3), NncWorkerError) << "a stopped worker takes nothing";
  worker.reset();  // the destructor after stop(): nothing left to join
}

TEST(NncWorker, TheQueuePathAllocatesNothingAfterStartUp) {
  std::vector<std::uint64_t> worker_allocs;
  worker_allocs.reserve(64);
  NncWorker worker(kPlain, nullptr, [&](const InsertionPlan&, int index) {
    worker_allocs.push_back(test::thread_allocations());  // reserved: no allocation here
    return report_of(index);  // a report of empty vectors and short strings: none either
  });
  const InsertionPlan plan;
  (void)worker.run(plan, 1);  // warm-up: first-use allocations of the thread, if any
  const test::AllocationScope requester;
  for (int i = 2; i <= 33; ++i) (void)worker.run(plan, i);
  EXPECT_EQ(requester.count(), 0u) << "submit/collect allocated on the requester";
  ASSERT_EQ(worker_allocs.size(), 33u);
  EXPECT_EQ(worker_allocs.back(), worker_allocs[1])
      << "the worker allocated between jobs (pop, push, semaphores)";
}

// The lock-step hand-over: a participant's insertion runs on its slot. The master (this test)
// sees one participant asleep until the job's deadline: the worker's sleep is the lender's,
// and the lender's wait on the worker holds no simulated time still.
TEST(NncWorker, ALockStepParticipantsInsertionSleepsOnItsSlot) {
  rt::SimClock master = rt::SimClock::create(rt::unique_shm_name("nncworker"));
  rt::SimClock clock = rt::SimClock::open(master.name());
  bool job_registered = false, requester_back = false, woke = false;
  NncWorker worker(kPlain, &clock, [&](const InsertionPlan&, int index) {
    job_registered = clock.registered_here();
    woke = clock.sleep_until(1000);
    return report_of(index);
  });
  std::binary_semaphore registered{0};
  std::thread requester([&] {
    const auto slot = clock.register_thread(1);
    registered.release();
    (void)worker.run(InsertionPlan{}, 1);
    requester_back = clock.registered_here();
  });
  registered.acquire();
  ASSERT_TRUE(master.wait_until_quiescent(60 * rt::kNanosPerSecond)) << "the job never slept";
  EXPECT_EQ(master.participants(), 1) << "the hand-over added no participant";
  EXPECT_EQ(master.earliest_wake(), std::optional<rt::Nanos>(1000));
  master.advance_to(1000);
  // The job's rank (1) runs once rank 0 is done at this instant, as cellsim releases it.
  ASSERT_TRUE(master.wait_until_quiescent(60 * rt::kNanosPerSecond));
  EXPECT_TRUE(master.release_next_rank());
  requester.join();
  EXPECT_TRUE(job_registered) << "the job ran on the lent slot";
  EXPECT_TRUE(woke);
  EXPECT_TRUE(requester_back) << "the requester has its slot again";
  EXPECT_EQ(master.participants(), 0);
}

TEST(NncWorker, ALockStepParticipantHasOneInsertionInFlight) {
  rt::SimClock master = rt::SimClock::create(rt::unique_shm_name("nncworker"));
  rt::SimClock clock = rt::SimClock::open(master.name());
  NncWorker worker(kPlain, &clock, [](const InsertionPlan&, int i) { return report_of(i); });
  const auto slot = clock.register_thread(1);
  const InsertionPlan plan;
  worker.submit(plan, 1);
  EXPECT_FALSE(clock.registered_here()) << "the slot is out with insertion 1";
  EXPECT_THROW(worker.submit(plan, 2), NncWorkerError);
  EXPECT_EQ(worker.collect().index, 1);
  EXPECT_TRUE(clock.registered_here());
}

TEST(NncWorkerSetup, UsesRacTomlsNncCpuAndPriorityOffTheSimulatedClock) {
  ThreadsConfig threads;
  threads.nnc_cpu = 1;
  threads.nnc_priority = 40;
  const rt::ThreadSetup real = nnc_worker_setup(threads, false);
  EXPECT_EQ(real.name, "rac-nnc");
  EXPECT_EQ(real.cpu, 1);
  EXPECT_EQ(real.priority, 40);
  const rt::ThreadSetup sim = nnc_worker_setup(threads, true);
  EXPECT_EQ(sim.cpu, 1);
  EXPECT_EQ(sim.priority, 0) << "lock-step: normal scheduling, like the other loops";
}

}  // namespace
}  // namespace rac::cell
