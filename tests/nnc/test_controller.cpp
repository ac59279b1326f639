// The per-insertion controller: predictions from the derived PKB, learning, learning states,
// retrain modes, statistics, and zero allocations after construction.
#include <gtest/gtest.h>

#include <algorithm>

#include "nnc/controller.hpp"
#include "nnc/derived_pkb.hpp"
#include "nnc/errors.hpp"
#include "nnc/wrench.hpp"
#include "tests/support/alloc_counter.hpp"

namespace rac::nnc {
namespace {

LearningProfile small_profile() {
  LearningProfile p;
  p.kb_capacity = 64;
  return p;
}

NncController make(const LearningProfile& p = small_profile(), PkbKind kind = PkbKind::kChamfered) {
  return NncController(p, FtScaling{}, derived_pkb(kind));
}

const Wrench kPressAndPush = wrench_of(3, 0, 3, 0, 0, 0);  // not a PKB pattern

TEST(NncController, PredictsThePrimitiveMotions) {
  NncController nnc = make();
  EXPECT_EQ(nnc.predict(Wrench::Zero()).motion, Motion::kZMinus);
  EXPECT_EQ(nnc.predict(wrench_of(0, 0, 9, 0, 0, 0)).motion, Motion::kZPlus);
  EXPECT_EQ(nnc.predict(wrench_of(6, 0, 0, 0, 0, 0)).motion, Motion::kXPlus);
  EXPECT_EQ(nnc.predict(wrench_of(0, -6, 0, 0, 0, 0)).motion, Motion::kYMinus);
  EXPECT_EQ(nnc.predict(wrench_of(0, 0, 0, 0, 0, -6)).motion, Motion::kRzMinus);
  EXPECT_EQ(nnc.last_rebuild().categories, 12);
  EXPECT_TRUE(nnc.last_rebuild().converged);
}

TEST(NncController, FlagsClampedAndInvalidWrenches) {
  NncController nnc = make();
  const auto clamped = nnc.predict(wrench_of(40, 0, 0, 0, 0, 0));
  EXPECT_EQ(clamped.clamped_mask, 1);
  EXPECT_EQ(clamped.motion, Motion::kXPlus);
  const auto nan = nnc.predict(wrench_of(std::nan(""), 0, 0, 0, 0, 0));
  EXPECT_FALSE(nan.motion);
  EXPECT_EQ(nan.reason, NoMotionReason::kInvalidWrench);
  EXPECT_EQ(nnc.stats().no_predictions, 1u);
}

TEST(NncController, LearnsAGoodPairAndThenPredictsIt) {
  NncController nnc = make();
  nnc.begin_insertion(1, LearningState::kOn);
  ASSERT_NE(nnc.predict(kPressAndPush).motion, Motion::kYPlus);
  const StepOutcome out =
      nnc.observe(kPressAndPush, Motion::kYPlus, wrench_of(0.2, 0, 0.2, 0, 0, 0), false);
  EXPECT_EQ(out.selection.decision, Decision::kLearn);
  EXPECT_TRUE(out.learnt);
  EXPECT_EQ(nnc.knowledge_base().size(), 13u);
  const KbPair& learnt = nnc.knowledge_base().pairs().back();
  EXPECT_EQ(learnt.origin, Origin::kLearnt);
  EXPECT_EQ(learnt.insertion, 1u);
  EXPECT_EQ(learnt.step, 1u);
  EXPECT_EQ(learnt.pattern, FtScaling{}.scale(kPressAndPush).values);
  EXPECT_EQ(nnc.predict(kPressAndPush).motion, Motion::kYPlus);
  EXPECT_EQ(nnc.stats().new_patterns, 1u);
  EXPECT_EQ(nnc.stats().learn_decisions, 1u);
  EXPECT_EQ(nnc.stats().retrain.count, 1u);
}

TEST(NncController, RecallAndErrorDecisionsLearnNothing) {
  NncController nnc = make();
  nnc.begin_insertion(1, LearningState::kOn);
  auto out = nnc.observe(kPressAndPush, Motion::kZPlus, Wrench::Zero(), false);  // Z axis
  EXPECT_EQ(out.selection.reason, DecisionReason::kInsertionAxisMotion);
  out = nnc.observe(kPressAndPush, Motion::kXMinus, wrench_of(2, 0, 2, 0, 0, 0), false);
  EXPECT_EQ(out.selection.decision, Decision::kRecall);
  out = nnc.observe(kPressAndPush, Motion::kXMinus, wrench_of(20, 0, 0, 0, 0, 0), false);
  EXPECT_EQ(out.selection.decision, Decision::kErrorRecovery);
  EXPECT_FALSE(out.learnt);
  EXPECT_EQ(nnc.knowledge_base().size(), 12u);
  EXPECT_EQ(nnc.stats().recall_decisions, 2u);
  EXPECT_EQ(nnc.stats().error_decisions, 1u);
  EXPECT_EQ(nnc.stats().steps, 3u);
}

TEST(NncController, LearningStatesOffStopAndStart) {
  NncController nnc = make();
  nnc.begin_insertion(1, LearningState::kOn);
  (void)nnc.observe(kPressAndPush, Motion::kYPlus, Wrench::Zero(), false);
  ASSERT_EQ(nnc.knowledge_base().learnt_size(), 1u);

  nnc.begin_insertion(2, LearningState::kOff);  // PKB only: the learnt pair is not used
  EXPECT_EQ(nnc.last_rebuild().pairs, 12);
  EXPECT_NE(nnc.predict(kPressAndPush).motion, Motion::kYPlus);
  auto out = nnc.observe(wrench_of(0, 3, 3, 0, 0, 0), Motion::kXPlus, Wrench::Zero(), false);
  EXPECT_EQ(out.skip, LearnSkip::kStateInhibits);
  EXPECT_EQ(nnc.knowledge_base().learnt_size(), 1u);  // kept, unused

  nnc.begin_insertion(3, LearningState::kStop);  // EKB used, frozen
  EXPECT_EQ(nnc.last_rebuild().pairs, 13);
  EXPECT_EQ(nnc.predict(kPressAndPush).motion, Motion::kYPlus);
  out = nnc.observe(wrench_of(0, 3, 3, 0, 0, 0), Motion::kXPlus, Wrench::Zero(), false);
  EXPECT_EQ(out.skip, LearnSkip::kStateInhibits);
  EXPECT_EQ(nnc.knowledge_base().size(), 13u);

  nnc.begin_insertion(4, LearningState::kStart);  // back to the PKB, then learn again
  EXPECT_EQ(nnc.knowledge_base().size(), 12u);
  EXPECT_NE(nnc.predict(kPressAndPush).motion, Motion::kYPlus);
  out = nnc.observe(wrench_of(0, 3, 3, 0, 0, 0), Motion::kXPlus, Wrench::Zero(), false);
  EXPECT_TRUE(out.learnt);
  EXPECT_EQ(nnc.stats().insertion, 4u);
  EXPECT_EQ(nnc.stats().new_patterns, 1u);
  EXPECT_EQ(nnc.stats().total_new_patterns, 2u);
}

TEST(NncController, IncrementalModeTrainsOnlyTheNewPair) {
  LearningProfile p = small_profile();
  p.retrain = RetrainMode::kIncremental;
  NncController nnc = make(p);
  nnc.begin_insertion(1, LearningState::kOn);
  const auto out = nnc.observe(kPressAndPush, Motion::kYPlus, Wrench::Zero(), false);
  EXPECT_TRUE(out.learnt);
  EXPECT_EQ(nnc.network().categories(), 13);
  EXPECT_EQ(nnc.predict(kPressAndPush).motion, Motion::kYPlus);
  EXPECT_EQ(nnc.last_rebuild().pairs, 12);  // no rebuild happened
}

TEST(NncController, FullKnowledgeBaseSkipsTheLearning) {
  LearningProfile p = small_profile();
  p.kb_capacity = 12;
  NncController nnc = make(p);
  const auto out = nnc.observe(kPressAndPush, Motion::kYPlus, Wrench::Zero(), false);
  EXPECT_EQ(out.skip, LearnSkip::kKnowledgeBaseFull);
  EXPECT_FALSE(out.learnt);
}

TEST(NncController, RejectsAKnowledgeBaseLargerThanItsCapacityAndBadProfiles) {
  LearningProfile p = small_profile();
  p.kb_capacity = 11;
  EXPECT_THROW(make(p), ParameterError);
  p = small_profile();
  p.network.rho_a = 2.0;
  EXPECT_THROW(make(p), ParameterError);
}

// A clock whose every read costs `cost` ns: a call that reads it twice (start, end) spent
// exactly `cost`, so the timing statistics have known values.
class CostingClock final : public rt::Clock {
 public:
  rt::Nanos cost = 0;
  [[nodiscard]] rt::Nanos now() const noexcept override {
    const rt::Nanos t = now_;
    now_ += cost;
    return t;
  }
  bool sleep_until(rt::Nanos deadline) noexcept override {
    now_ = std::max(now_, deadline);
    return true;
  }
  [[nodiscard]] rt::ClockKind kind() const noexcept override { return rt::ClockKind::kReal; }

 private:
  mutable rt::Nanos now_ = 1'000'000;
};

TEST(NncController, RecordsTimingOfPredictAndRetrain) {
  CostingClock clock;
  NncController nnc(small_profile(), FtScaling{}, derived_pkb(PkbKind::kChamfered), clock);
  nnc.begin_insertion(1, LearningState::kOn);
  for (const rt::Nanos cost : {100, 700, 200}) {  // the longest in the middle: max != last
    clock.cost = cost;
    (void)nnc.predict(Wrench::Zero());
  }
  EXPECT_EQ(nnc.stats().predict.count, 3u);
  EXPECT_EQ(nnc.stats().predict.last_ns, 200);
  EXPECT_EQ(nnc.stats().predict.max_ns, 700);
  EXPECT_EQ(nnc.stats().predict.total_ns, 1000);
  EXPECT_EQ(nnc.stats().retrain.count, 0u);

  clock.cost = 5000;  // a learnt pair: one full rebuild, timed once
  ASSERT_TRUE(nnc.observe(kPressAndPush, Motion::kYPlus, Wrench::Zero(), false).learnt);
  EXPECT_EQ(nnc.stats().retrain.count, 1u);
  EXPECT_EQ(nnc.stats().retrain.last_ns, 5000);
  EXPECT_EQ(nnc.stats().retrain.max_ns, 5000);
  EXPECT_EQ(nnc.stats().processing_ns, 1000 + 5000);
  clock.cost = 0;  // a recall is not timed as work: nothing changes
  (void)nnc.observe(kPressAndPush, Motion::kXMinus, wrench_of(2, 0, 2, 0, 0, 0), false);
  EXPECT_EQ(nnc.stats().processing_ns, 6000);

  // The next insertion starts its processing time at zero; predict and retrain keep theirs.
  nnc.begin_insertion(2, LearningState::kOn);
  EXPECT_EQ(nnc.stats().processing_ns, 0);
  clock.cost = 50;
  (void)nnc.predict(Wrench::Zero());
  EXPECT_EQ(nnc.stats().processing_ns, 50);
  EXPECT_EQ(nnc.stats().predict.count, 4u);
  EXPECT_EQ(nnc.stats().predict.last_ns, 50);
  EXPECT_EQ(nnc.stats().predict.max_ns, 700);
  EXPECT_EQ(nnc.stats().predict.total_ns, 1050);
  EXPECT_EQ(nnc.stats().retrain.total_ns, 5000);
}

TEST(NncControllerNoAlloc, BeginPredictObserveAndRebuildAllocateNothing) {
  NncController nnc = make(small_profile(), PkbKind::kChamferPrime);
  std::uint64_t allocations = 0;
  int learnt = 0;
  {
    const test::AllocationScope scope;
    for (std::uint32_t insertion = 1; insertion <= 4; ++insertion) {
      nnc.begin_insertion(insertion, insertion == 3 ? LearningState::kStart : LearningState::kOn);
      for (int step = 0; step < 10; ++step) {
        const Wrench before = wrench_of(0.3 * step, -0.2 * step, 2 + 0.1 * step, 0.1 * step, 0, 0);
        (void)nnc.predict(before);
        learnt += nnc.observe(before, Motion::kXPlus, before * 0.05, false).learnt ? 1 : 0;
      }
    }
    allocations = scope.count();
  }
  EXPECT_GT(learnt, 0);
  EXPECT_EQ(allocations, 0u);
}

TEST(NncControllerNoAlloc, NetworkTrainAndPredictAllocateNothingOnceBuilt) {
  FuzzyArtmap net(6, 12, 256, 12, FamParams{});
  Pattern a = Pattern::Constant(0.5);
  Eigen::VectorXd b = Eigen::VectorXd::Zero(12);
  std::uint64_t allocations = 0;
  {
    const test::AllocationScope scope;
    for (int i = 0; i < 100; ++i) {
      a[i % 6] = (i % 10) / 10.0;
      b.setZero();
      b[i % 12] = 1.0;
      (void)net.train_one(a, b);
      (void)net.predict(a);
    }
    allocations = scope.count();
  }
  EXPECT_GT(net.art_a().committed(), 1);
  EXPECT_EQ(allocations, 0u);
}

}  // namespace
}  // namespace rac::nnc
