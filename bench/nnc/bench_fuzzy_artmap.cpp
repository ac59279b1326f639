// Fuzzy ARTMAP micro-benchmarks on the cell's shapes (6 F/T inputs -> 12 complement coded,
// 12 motions): predict and train_one at 12, 100 and 1000 ART_a categories, and the cell's
// full retrain of a 100-pair knowledge base (2 epochs) against incremental training.
// Targets (issue #3): predict at 1000 categories < 5 us; full retrain of 100 pairs < 200 us.
// Run: rac-bench-nnc --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <random>
#include <vector>

#include "nnc/derived_pkb.hpp"
#include "nnc/fuzzy_artmap.hpp"
#include "nnc/motion_network.hpp"

namespace rac::nnc {
namespace {

constexpr Eigen::Index kMotions = static_cast<Eigen::Index>(kMotionCount);

Eigen::VectorXd one_hot(std::size_t k) {
  Eigen::VectorXd b = Eigen::VectorXd::Zero(kMotions);
  b[static_cast<Eigen::Index>(k % kMotionCount)] = 1.0;
  return b;
}

/// A cell-shaped network grown to exactly `categories` ART_a nodes with random patterns
/// (high vigilance while growing, so each new pattern commits a node), and the patterns.
struct Grown {
  FuzzyArtmap net;
  std::vector<Pattern> patterns;
  std::vector<Eigen::VectorXd> labels;
};

Grown grow(Eigen::Index categories, unsigned seed) {
  FamParams grow_params;
  grow_params.rho_a = 0.999;
  Grown g{FuzzyArtmap(6, kMotions, categories + 64, kMotions, grow_params), {}, {}};
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  while (g.net.art_a().committed() < categories) {
    Pattern p;
    for (int k = 0; k < 6; ++k) p[k] = u(rng);
    Eigen::VectorXd b = one_hot(rng() % kMotionCount);
    if (g.net.train_one(p, b).status == TrainStatus::kNewCategory) {
      g.patterns.push_back(p);
      g.labels.push_back(b);
    }
  }
  return g;
}

/// The same network seen with the cell's baseline ρ̄_a = 0.2 (weights copied across).
FuzzyArtmap with_cell_params(const Grown& g, Eigen::Index categories) {
  FuzzyArtmap net(6, kMotions, categories + 64, kMotions, FamParams{});
  for (std::size_t i = 0; i < g.patterns.size(); ++i)
    (void)net.train_one(g.patterns[i], g.labels[i]);
  return net;
}

std::vector<Pattern> probes(unsigned seed, int n) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<Pattern> out(static_cast<std::size_t>(n));
  for (auto& p : out) {
    for (int k = 0; k < 6; ++k) p[k] = u(rng);
  }
  return out;
}

void BM_Predict(benchmark::State& state) {
  const auto categories = static_cast<Eigen::Index>(state.range(0));
  Grown g = grow(categories, 42);
  const auto inputs = probes(7, 256);
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(g.net.predict(inputs[i++ & 255]));
  }
  state.counters["categories"] = static_cast<double>(g.net.art_a().committed());
}
BENCHMARK(BM_Predict)->Arg(12)->Arg(100)->Arg(1000);

/// train_one of a pair the network already holds (a full search that resonates at once).
void BM_TrainOneKnown(benchmark::State& state) {
  const auto categories = static_cast<Eigen::Index>(state.range(0));
  Grown g = grow(categories, 42);
  std::size_t i = 0;
  for (auto _ : state) {
    const std::size_t k = i++ % g.patterns.size();
    benchmark::DoNotOptimize(g.net.train_one(g.patterns[k], g.labels[k]));
  }
  state.counters["categories"] = static_cast<double>(g.net.art_a().committed());
}
BENCHMARK(BM_TrainOneKnown)->Arg(12)->Arg(100)->Arg(1000);

/// train_one of a novel pair with the cell's ρ̄_a = 0.2: match tracking through the
/// categories, usually ending in a commit. The network is restored (untimed) every time.
void BM_TrainOneNovel(benchmark::State& state) {
  const auto categories = static_cast<Eigen::Index>(state.range(0));
  const Grown g = grow(categories, 42);
  const FuzzyArtmap pristine = with_cell_params(g, categories);
  FuzzyArtmap net = pristine;
  const auto inputs = probes(9, 256);
  std::size_t i = 0;
  for (auto _ : state) {
    state.PauseTiming();
    net = pristine;  // same sizes: no reallocation
    state.ResumeTiming();
    const std::size_t k = i++;
    benchmark::DoNotOptimize(net.train_one(inputs[k & 255], one_hot(k * 5 + 3)));
  }
  state.counters["categories"] = static_cast<double>(pristine.art_a().committed());
}
BENCHMARK(BM_TrainOneNovel)->Arg(12)->Arg(100)->Arg(1000);

/// A 100-pair knowledge base: the derived PKB plus 88 learnt-like pairs (contact patterns
/// around the PKB ones, with their relieving motions).
KnowledgeBase kb_of_100() {
  KnowledgeBase kb = derived_pkb(PkbKind::kChamfered);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.04);
  std::uint32_t step = 0;
  while (kb.size() < 100) {
    const KbPair& base = kb.pairs()[1 + rng() % 11];  // a contact pair (not free space)
    Pattern p = base.pattern;
    for (int k = 0; k < 6; ++k) p[k] = std::clamp(p[k] + noise(rng), 0.0, 1.0);
    ++step;
    (void)kb.try_add_learnt(p, base.motion, 1 + step / 10, step);
  }
  return kb;
}

void BM_FullRetrain100Pairs(benchmark::State& state) {
  const KnowledgeBase kb = kb_of_100();
  MotionNetwork net(FamParams{}, 200);
  RebuildReport report;
  for (auto _ : state) {
    report = net.rebuild(kb.pairs());
    benchmark::DoNotOptimize(report);
  }
  state.counters["pairs"] = static_cast<double>(kb.size());
  state.counters["categories"] = static_cast<double>(report.categories);
}
BENCHMARK(BM_FullRetrain100Pairs);

/// The alternative: the PKB built once, then each learnt pair presented once on its own
/// (what RetrainMode::kIncremental does per accepted pair); timed for all 88 together.
void BM_Incremental88Pairs(benchmark::State& state) {
  const KnowledgeBase kb = kb_of_100();
  MotionNetwork net(FamParams{}, 200);
  MotionNetwork full(FamParams{}, 200);
  (void)full.rebuild(kb.pairs());
  for (auto _ : state) {
    state.PauseTiming();
    (void)net.rebuild(kb.pkb());
    state.ResumeTiming();
    for (const KbPair& pair : kb.pairs().subspan(kb.pkb_size())) {
      benchmark::DoNotOptimize(net.train(pair.pattern, pair.motion));
    }
  }
  int agree = 0;
  const auto inputs = probes(11, 1000);
  for (const Pattern& p : inputs) agree += net.predict(p).motion == full.predict(p).motion ? 1 : 0;
  state.counters["categories"] = static_cast<double>(net.categories());
  state.counters["categories_full"] = static_cast<double>(full.categories());
  state.counters["agree_per_1000_probes"] = agree;
}
BENCHMARK(BM_Incremental88Pairs);

}  // namespace
}  // namespace rac::nnc

BENCHMARK_MAIN();
