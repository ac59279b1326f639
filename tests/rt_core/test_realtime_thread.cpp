// RtThread against the kernel: what the thread itself reads back (pthread_getschedparam,
// sched_getaffinity from inside its body), with SCHED_FIFO allowed and without it.
//
// Whether SCHED_FIFO is allowed is probed independently of the code under test (a plain
// std::thread asks for it), so a product that wrongly failed to get it on a privileged host
// fails here instead of being taken for an unprivileged one. The fallback's "one warning per
// process" needs a process of its own: that test runs in a re-executed child (gtest's
// threadsafe death-test style) that drops CAP_SYS_NICE and RLIMIT_RTPRIO first, so it runs on
// every host, privileged or not.
#include <gtest/gtest.h>
#include <linux/capability.h>
#include <pthread.h>
#include <sched.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>

#include "rt/core/realtime_thread.hpp"
#include "tests/support/thread_seen.hpp"

namespace {

using SeenFromInside = rac::test::ThreadSeen;
using rac::test::fifo_permitted;
using rac::test::look_at_self;

TEST(RealtimeThread, TheThreadRunsWithTheRequestedNameCpuPolicyAndPriority) {
  const bool privileged = fifo_permitted();
  rac::rt::RtThread t;
  SeenFromInside seen;
  t.start({"rac-test", 0, 50, 16 * 1024}, [&] { seen = look_at_self(); });
  t.join();
  EXPECT_EQ(seen.name, "rac-test");
  EXPECT_EQ(seen.cpu, 0);
  EXPECT_EQ(seen.allowed_cpus, 1) << "pinned to one CPU";
  EXPECT_TRUE(seen.allowed_cpu0);
  EXPECT_TRUE(t.report().affinity.ok) << t.report().to_text();
  if (privileged) {
    EXPECT_TRUE(t.report().realtime()) << t.report().to_text();
    EXPECT_EQ(seen.policy, SCHED_FIFO) << "policy " << seen.policy;
    EXPECT_EQ(seen.priority, 50);
  } else {
    // The fallback: the body still ran, under normal scheduling, and the report says why.
    EXPECT_FALSE(t.report().realtime());
    EXPECT_EQ(seen.policy, SCHED_OTHER) << "policy " << seen.policy;
    EXPECT_NE(t.report().scheduler.reason.find("SCHED_FIFO 50"), std::string::npos)
        << t.report().to_text();
    EXPECT_TRUE(rac::rt::rt_fallback_active());
  }
  std::printf("SCHED_FIFO %s on this host\n", privileged ? "allowed" : "not allowed");
}

TEST(RealtimeThread, PriorityZeroLeavesNormalSchedulingAndTheAffinityAlone) {
  const SeenFromInside creator = look_at_self();
  rac::rt::RtThread t;
  SeenFromInside seen;
  t.start({"rac-plain", -1, 0, 0}, [&] { seen = look_at_self(); });
  t.join();
  EXPECT_TRUE(t.report().realtime()) << t.report().to_text();  // it asked for none
  EXPECT_EQ(seen.policy, SCHED_OTHER);
  EXPECT_EQ(seen.allowed_cpus, creator.allowed_cpus) << "cpu -1 leaves the affinity alone";
}

// Takes SCHED_FIFO away from this process: CAP_SYS_NICE out of the effective and permitted
// sets (a capability is per thread; threads created later inherit it) and RLIMIT_RTPRIO 0.
bool drop_realtime_privileges() {
  __user_cap_header_struct header{_LINUX_CAPABILITY_VERSION_3, 0};
  __user_cap_data_struct data[_LINUX_CAPABILITY_U32S_3] = {};
  if (syscall(SYS_capget, &header, data) != 0) return false;
  const unsigned word = CAP_SYS_NICE / 32;
  const unsigned bit = 1u << (CAP_SYS_NICE % 32);
  data[word].effective &= ~bit;
  data[word].permitted &= ~bit;
  data[word].inheritable &= ~bit;
  if (syscall(SYS_capset, &header, data) != 0) return false;
  const rlimit none{0, 0};
  return setrlimit(RLIMIT_RTPRIO, &none) == 0;
}

int count_of(const std::string& text, const std::string& needle) {
  int n = 0;
  for (auto at = text.find(needle); at != std::string::npos; at = text.find(needle, at + 1)) ++n;
  return n;
}

// Runs in the death-test child; exits 0 with "fallback as documented" when every check holds,
// else 1 with what did not.
[[noreturn]] void unprivileged_fallback_in_a_fresh_process() {
  std::string failures;
  auto check = [&](bool ok, const std::string& what) {
    if (!ok) failures += "  " + what + "\n";
  };
  check(drop_realtime_privileges(), "could not drop CAP_SYS_NICE / RLIMIT_RTPRIO");
  check(!fifo_permitted(), "SCHED_FIFO still allowed after dropping the privileges");
  check(!rac::rt::rt_fallback_active(), "the fallback flag was set before any thread started");
  SeenFromInside first_seen;
  SeenFromInside second_seen;
  testing::internal::CaptureStderr();
  {
    rac::rt::RtThread first;
    rac::rt::RtThread second;
    first.start({"rac-first", -1, 50, 0}, [&] { first_seen = look_at_self(); });
    second.start({"rac-second", -1, 60, 0}, [&] { second_seen = look_at_self(); });
    first.join();
    second.join();
    check(!first.report().realtime() && !second.report().realtime(),
          "a report says realtime: " + first.report().to_text());
    check(first.report().scheduler.reason.find("SCHED_FIFO 50") != std::string::npos,
          "the first reason does not name SCHED_FIFO 50: " + first.report().scheduler.reason);
  }
  const std::string err = testing::internal::GetCapturedStderr();
  check(first_seen.name == "rac-first" && second_seen.name == "rac-second", "bodies did not run");
  check(first_seen.policy == SCHED_OTHER && second_seen.policy == SCHED_OTHER,
        "a body ran under policy " + std::to_string(first_seen.policy) + "/" +
            std::to_string(second_seen.policy));
  check(rac::rt::rt_fallback_active(), "the fallback flag is not set");
  check(count_of(err, "warning: real-time scheduling unavailable") == 1,
        "not exactly one warning on stderr: [" + err + "]");
  check(err.find("rac-first: pthread_setschedparam(SCHED_FIFO 50)") != std::string::npos,
        "the warning does not give the first reason: [" + err + "]");
  if (!failures.empty()) {
    std::fprintf(stderr, "fallback not as documented:\n%s", failures.c_str());
    std::_Exit(1);
  }
  std::fprintf(stderr, "fallback as documented\n");
  std::_Exit(0);
}

TEST(RealtimeThreadFallback, WithoutPrivilegesBodiesRunNormallyWithOneWarningAndTheFlag) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");  // a fresh process: the warning is per process
  EXPECT_EXIT(unprivileged_fallback_in_a_fresh_process(), testing::ExitedWithCode(0),
              "fallback as documented");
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

}  // namespace
