// The pattern-motion selection rule, every branch, and the learning states' names.
#include <gtest/gtest.h>

#include <limits>

#include "nnc/errors.hpp"
#include "nnc/learning_state.hpp"
#include "nnc/selection.hpp"

namespace rac::nnc {
namespace {

Wrench fz(double v) {
  Wrench w = Wrench::Zero();
  w[2] = v;
  return w;
}

const SelectionRules kRules{};  // factor 0.1, F_limit 15

TEST(NncSelection, LearnsWhenTheForceDropsTenfoldOnALateralMotionInContact) {
  const Selection s = select_pattern_motion(fz(10), Motion::kXPlus, fz(0.9), false, kRules);
  EXPECT_EQ(s.decision, Decision::kLearn);
  EXPECT_EQ(s.reason, DecisionReason::kForceDropped);
  EXPECT_DOUBLE_EQ(s.f_before, 10.0);
  EXPECT_DOUBLE_EQ(s.f_after, 0.9);
}

TEST(NncSelection, MagnitudeIsTheNormOfAllSixComponents) {
  Wrench w;
  w << 1, 2, 2, 0, 0, 4;  // sqrt(1 + 4 + 4 + 16) = 5
  const Selection s = select_pattern_motion(w, Motion::kRzPlus, Wrench::Zero(), false, kRules);
  EXPECT_DOUBLE_EQ(s.f_before, 5.0);
}

TEST(NncSelection, ExactlyTenPercentIsOnlyRecall) {
  const Selection s = select_pattern_motion(fz(10), Motion::kXPlus, fz(1.0), false, kRules);
  EXPECT_EQ(s.decision, Decision::kRecall);
  EXPECT_EQ(s.reason, DecisionReason::kInsufficientDrop);
}

TEST(NncSelection, InsertionAxisMotionsAreNeverLearnt) {
  for (const Motion m : {Motion::kZPlus, Motion::kZMinus}) {
    const Selection s = select_pattern_motion(fz(10), m, fz(0.5), false, kRules);
    EXPECT_EQ(s.decision, Decision::kRecall);
    EXPECT_EQ(s.reason, DecisionReason::kInsertionAxisMotion);
  }
}

TEST(NncSelection, FreeSpaceStepsAreNeverLearnt) {
  const Selection s = select_pattern_motion(fz(10), Motion::kYMinus, fz(0.5), true, kRules);
  EXPECT_EQ(s.decision, Decision::kRecall);
  EXPECT_EQ(s.reason, DecisionReason::kFreeSpaceStep);
}

TEST(NncSelection, NoForceBeforeMeansRecall) {
  const Selection s =
      select_pattern_motion(Wrench::Zero(), Motion::kXPlus, Wrench::Zero(), true, kRules);
  EXPECT_EQ(s.decision, Decision::kRecall);
  EXPECT_EQ(s.reason, DecisionReason::kInsufficientDrop);
}

TEST(NncSelection, ForceLimitAfterOrBeforeIsErrorRecovery) {
  auto s = select_pattern_motion(fz(5), Motion::kXPlus, fz(15), false, kRules);
  EXPECT_EQ(s.decision, Decision::kErrorRecovery);
  EXPECT_EQ(s.reason, DecisionReason::kForceLimitAfter);
  s = select_pattern_motion(fz(15), Motion::kXPlus, fz(0.1), false, kRules);
  EXPECT_EQ(s.decision, Decision::kErrorRecovery);
  EXPECT_EQ(s.reason, DecisionReason::kForceLimitBefore);
  s = select_pattern_motion(fz(14.99), Motion::kXPlus, fz(14.99), false, kRules);
  EXPECT_EQ(s.decision, Decision::kRecall);
}

TEST(NncSelection, NanIsErrorRecovery) {
  const auto s = select_pattern_motion(fz(std::numeric_limits<double>::quiet_NaN()), Motion::kXPlus,
                                       fz(1), false, kRules);
  EXPECT_EQ(s.decision, Decision::kErrorRecovery);
  EXPECT_EQ(s.reason, DecisionReason::kInvalidWrench);
}

TEST(NncSelection, RulesAreConfigurable) {
  SelectionRules r;
  r.learn_factor = 0.5;
  r.reject_insertion_axis = false;
  r.reject_free_space = false;
  r.limit_applies_before = false;
  r.force_limit = 20;
  EXPECT_EQ(select_pattern_motion(fz(10), Motion::kZPlus, fz(4), true, r).decision,
            Decision::kLearn);
  EXPECT_EQ(select_pattern_motion(fz(25), Motion::kXPlus, fz(4), false, r).decision,
            Decision::kLearn);
  r.learn_factor = 0.0;
  EXPECT_THROW(validate(r), ParameterError);
  r.learn_factor = 0.1;
  r.force_limit = -1;
  EXPECT_THROW(validate(r), ParameterError);
}

TEST(NncSelection, EveryDecisionAndReasonHasAName) {
  EXPECT_EQ(to_string(Decision::kLearn), "learn");
  EXPECT_EQ(to_string(Decision::kRecall), "recall");
  EXPECT_EQ(to_string(Decision::kErrorRecovery), "error-recovery");
  for (int r = 0; r <= static_cast<int>(DecisionReason::kInvalidWrench); ++r) {
    EXPECT_NE(to_string(static_cast<DecisionReason>(r)), "unknown");
  }
}

TEST(NncLearningStates, NamesRoundTripAndSayWhatLearns) {
  for (const auto s :
       {LearningState::kOn, LearningState::kOff, LearningState::kStart, LearningState::kStop}) {
    EXPECT_EQ(parse_learning_state(to_string(s)), s);
  }
  EXPECT_EQ(parse_learning_state("start"), LearningState::kStart);
  EXPECT_FALSE(parse_learning_state("PAUSE"));
  EXPECT_TRUE(learns(LearningState::kOn));
  EXPECT_TRUE(learns(LearningState::kStart));
  EXPECT_FALSE(learns(LearningState::kOff));
  EXPECT_FALSE(learns(LearningState::kStop));
  EXPECT_TRUE(uses_pkb_only(LearningState::kOff));
}

}  // namespace
}  // namespace rac::nnc
