// Contact model cost: one 0.4 mm ALTER increment in contact (the per-step physics of an
// insertion), a free-space increment, and a full `probe` from free space.
#include <benchmark/benchmark.h>

#include "io/sim/contact_model.hpp"
#include "io/sim/parts.hpp"

namespace {

rac::sim::PartsConfig parts(const char* name) {
  return rac::sim::load_parts(RAC_BENCH_CONFIG_DIR, name);
}

// Descends 0.4 mm per iteration into the chamfer from an offset, like the approach of an
// insertion; restarts above every 30 increments so every pass sees the same contact path.
void BM_IncrementInContact(benchmark::State& state, const char* name) {
  rac::sim::ContactModel m(parts(name), {});
  int k = 0;
  const auto evaluations = m.evaluations();
  for (auto _ : state) {
    if (k % 30 == 0) {
      state.PauseTiming();
      m.reset({-0.8, 0.3, 0.5, 0, 0, 1.0});
      state.ResumeTiming();
    }
    ++k;
    benchmark::DoNotOptimize(
        m.move_to({-0.8, 0.3, 0.5 - 0.4 * (k % 30 == 0 ? 30 : k % 30), 0, 0, 1.0}));
  }
  state.counters["evaluations_per_increment"] = benchmark::Counter(
      static_cast<double>(m.evaluations() - evaluations) / static_cast<double>(state.iterations()));
}

BENCHMARK_CAPTURE(BM_IncrementInContact, circular, "circular-chamfered");
BENCHMARK_CAPTURE(BM_IncrementInContact, square, "square-chamfered");
BENCHMARK_CAPTURE(BM_IncrementInContact, radiused_square, "radiused-square-chamfered");
BENCHMARK_CAPTURE(BM_IncrementInContact, circular_chamferless, "circular-chamferless");

void BM_IncrementInFreeSpace(benchmark::State& state) {
  rac::sim::ContactModel m(parts("circular-chamfered"), {});
  m.reset({30, 0, 8, 0, 0, 0});
  double z = 8.0;
  for (auto _ : state) {
    z = z > 4.0 ? z - 0.4 : 8.0;
    benchmark::DoNotOptimize(m.move_to({30, 0, z, 0, 0, 0}));
  }
}
BENCHMARK(BM_IncrementInFreeSpace);

void BM_ProbeTwoPoint(benchmark::State& state) {
  rac::sim::ContactModel m(parts("circular-chamferless"), {});
  for (auto _ : state) benchmark::DoNotOptimize(m.probe_static({0, 0, -12, 0, 0.6, 0}));
}
BENCHMARK(BM_ProbeTwoPoint)->Unit(benchmark::kMicrosecond);

void BM_ProbeChamfer(benchmark::State& state) {
  rac::sim::ContactModel m(parts("circular-chamfered"), {});
  for (auto _ : state) benchmark::DoNotOptimize(m.probe_static({-1, 0, -3.5, 0, 0, 0}));
}
BENCHMARK(BM_ProbeChamfer)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
