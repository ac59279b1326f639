#pragma once
// What a thread sees of itself from inside its body (name, CPU, policy, priority, affinity),
// and whether this process may use SCHED_FIFO at all, asked by a throwaway std::thread rather
// than by the code under test, so a product that wrongly failed to get it on a privileged host
// is not taken for an unprivileged one. Used by the tests of RtThread and of the NNC worker.
#include <pthread.h>
#include <sched.h>

#include <string>
#include <thread>

namespace rac::test {

struct ThreadSeen {
  std::thread::id id;
  std::string name;
  int cpu = -2;
  int policy = -1;
  int priority = -1;
  int allowed_cpus = -1;      // CPUs in its affinity mask
  bool allowed_cpu0 = false;  // CPU 0 among them
};

inline ThreadSeen look_at_self() {
  ThreadSeen seen;
  seen.id = std::this_thread::get_id();
  char name[16] = {};
  pthread_getname_np(pthread_self(), name, sizeof name);
  seen.name = name;
  seen.cpu = sched_getcpu();
  sched_param param{};
  if (pthread_getschedparam(pthread_self(), &seen.policy, &param) == 0) {
    seen.priority = param.sched_priority;
  }
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) == 0) {
    seen.allowed_cpus = CPU_COUNT(&set);
    seen.allowed_cpu0 = CPU_ISSET(0, &set);
  }
  return seen;
}

inline bool fifo_permitted() {
  bool permitted = false;
  std::thread probe([&] {
    sched_param param{};
    param.sched_priority = 1;
    permitted = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param) == 0;
  });
  probe.join();
  return permitted;
}

}  // namespace rac::test
