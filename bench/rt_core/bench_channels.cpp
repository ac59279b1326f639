// Micro-benchmarks of the RT channels: single-threaded push/pop cost, and a ping-pong
// round trip across two threads (the cost of handing a value to another core and back).
#include <benchmark/benchmark.h>

#include <atomic>
#include <thread>

#include "rt/core/mailbox.hpp"
#include "rt/core/spsc_channel.hpp"

namespace {
struct Wrench {
  std::uint64_t seq;
  double v[6];
};

void BM_SpscPushPop(benchmark::State& state) {
  rac::rt::SpscChannel<Wrench> ch(1024);
  Wrench w{0, {}};
  for (auto _ : state) {
    (void)ch.try_push(w);
    benchmark::DoNotOptimize(ch.try_pop());
  }
}
BENCHMARK(BM_SpscPushPop);

void BM_MailboxPublishRead(benchmark::State& state) {
  rac::rt::Mailbox<Wrench> box;
  Wrench w{0, {}};
  for (auto _ : state) {
    ++w.seq;
    box.publish(w);
    benchmark::DoNotOptimize(box.read());
  }
}
BENCHMARK(BM_MailboxPublishRead);

void BM_SpscPingPong(benchmark::State& state) {
  rac::rt::SpscChannel<std::uint64_t> ping(64);
  rac::rt::SpscChannel<std::uint64_t> pong(64);
  std::atomic<bool> stop{false};
  std::thread echo([&] {
    while (!stop.load(std::memory_order_relaxed)) {
      if (auto v = ping.try_pop()) {
        while (!pong.try_push(*v)) {
        }
      }
    }
  });
  std::uint64_t i = 0;
  for (auto _ : state) {
    while (!ping.try_push(i)) {
    }
    std::optional<std::uint64_t> back;
    while (!(back = pong.try_pop())) {
    }
    benchmark::DoNotOptimize(*back);
    ++i;
  }
  stop = true;
  echo.join();
}
BENCHMARK(BM_SpscPingPong)->UseRealTime();

void BM_MailboxPingPong(benchmark::State& state) {
  rac::rt::Mailbox<Wrench> there;
  rac::rt::Mailbox<Wrench> back;
  std::atomic<bool> stop{false};
  std::thread echo([&] {
    std::uint64_t seen = 0;
    while (!stop.load(std::memory_order_relaxed)) {
      const Wrench& w = there.read();
      if (w.seq != seen) {
        seen = w.seq;
        back.publish(w);
      }
    }
  });
  Wrench w{0, {}};
  for (auto _ : state) {
    ++w.seq;
    there.publish(w);
    while (back.read().seq != w.seq) {
    }
  }
  stop = true;
  echo.join();
}
BENCHMARK(BM_MailboxPingPong)->UseRealTime();
}  // namespace

BENCHMARK_MAIN();
