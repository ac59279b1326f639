// JR3 micro-benchmarks: the sampler's per-cycle cost (target < 2 µs median) and the DSP
// emulation's cost per 8 kHz sample. Run with --benchmark_repetitions=N to get medians.
#include <benchmark/benchmark.h>

#include <vector>

#include "io/jr3/dsp_emulator.hpp"
#include "io/jr3/reader.hpp"
#include "rt/cell/sampler/sampler.hpp"

namespace {
using namespace rac::jr3;

Wrench contact(std::uint64_t n) {
  Wrench w;
  const double s = static_cast<double>(n % 1000) * 0.01;
  w << 1 + s, -2, 5 - s, 0.5, -0.25 * s, 1;
  return w;
}

// One DSP step per iteration (filters, peaks, thresholds, counters) on memory we own.
void BM_DspEmulatorStep(benchmark::State& state) {
  std::vector<std::uint32_t> words(kDataAreaWords);
  DspEmulator dsp{DataArea(words.data())};
  std::uint64_t n = 0;
  for (auto _ : state) {
    dsp.step(contact(n++));
    benchmark::ClobberMemory();
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_DspEmulatorStep);

// One sampler cycle per iteration. The DSP steps every 16th iteration (its cost, ~1/16 of a
// DSP step, is inside the figure) so count1 advances and the "new data" path runs; the
// telemetry consumer drains every 1024 cycles, as the logger thread would.
void BM_SamplerStep(benchmark::State& state) {
  std::vector<std::uint32_t> words(kDataAreaWords);
  const DataArea area(words.data());
  DspEmulator dsp(area);
  rac::cell::Sampler sampler(area, rac::cell::SamplerConfig{});
  std::uint64_t n = 0;
  rac::rt::Nanos t = 0;
  for (auto _ : state) {
    if (n % 16 == 0) dsp.step(contact(n));
    if (n % 1024 == 0) {
      while (sampler.telemetry().try_pop()) {
      }
    }
    ++n;
    t += 125'000;
    benchmark::DoNotOptimize(sampler.step(t));
  }
}
BENCHMARK(BM_SamplerStep);

// A DSP step then a sampler step per iteration: both sides of one 8 kHz sample.
void BM_DspStepThenSamplerStep(benchmark::State& state) {
  std::vector<std::uint32_t> words(kDataAreaWords);
  const DataArea area(words.data());
  DspEmulator dsp(area);
  rac::cell::Sampler sampler(area, rac::cell::SamplerConfig{});
  std::uint64_t n = 0;
  rac::rt::Nanos t = 0;
  for (auto _ : state) {
    dsp.step(contact(n++));
    t += 125'000;
    benchmark::DoNotOptimize(sampler.step(t));
    benchmark::DoNotOptimize(sampler.telemetry().try_pop());
  }
}
BENCHMARK(BM_DspStepThenSamplerStep);

void BM_ReaderReadFilter(benchmark::State& state) {
  std::vector<std::uint32_t> words(kDataAreaWords);
  const DataArea area(words.data());
  DspEmulator dsp(area);
  dsp.step(contact(0));
  Reader reader(area);
  FilterReading r;
  for (auto _ : state) benchmark::DoNotOptimize(reader.read_filter(3, r));
}
BENCHMARK(BM_ReaderReadFilter);

}  // namespace

BENCHMARK_MAIN();
