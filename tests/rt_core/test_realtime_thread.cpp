#include <gtest/gtest.h>

#include <pthread.h>

#include "rt/core/realtime_thread.hpp"

TEST(RealtimeThread, NamesAndPinsTheThreadAndRunsTheBodyEvenWithoutPrivileges) {
  rac::rt::RtThread t;
  std::string seen_name;
  int seen_cpu = -2;
  t.start({"rac-test", 0, 50, 16 * 1024}, [&] {
    char name[16] = {};
    pthread_getname_np(pthread_self(), name, sizeof name);
    seen_name = name;
    seen_cpu = sched_getcpu();
  });
  t.join();
  EXPECT_EQ(seen_name, "rac-test");
  EXPECT_EQ(seen_cpu, 0);
  EXPECT_TRUE(t.report().affinity.ok) << t.report().to_text();
  if (!t.report().scheduler.ok) {
    // Not privileged: the reason is the pthread error text, and the fallback is flagged.
    EXPECT_NE(t.report().scheduler.reason.find("SCHED_FIFO"), std::string::npos);
    EXPECT_TRUE(rac::rt::rt_fallback_active());
  }
}

TEST(RealtimeThread, BadCpuIsReportedNotFatal) {
  rac::rt::RtThread t;
  bool ran = false;
  t.start({"rac-badcpu", 1000, 0, 0}, [&] { ran = true; });
  t.join();
  EXPECT_TRUE(ran);
  EXPECT_FALSE(t.report().affinity.ok);
  EXPECT_NE(t.report().affinity.reason.find("cpu 1000"), std::string::npos);
}
