// Fuzzy ARTMAP: match tracking, F2 shutdown, baseline reset, prediction, map field, inputs.
// One input feature (a in [0, 1], I = (a, 1 - a)) and two labels, α = 0.001, ε = 0.001.
#include <gtest/gtest.h>

#include <limits>

#include "nnc/errors.hpp"
#include "nnc/fuzzy_artmap.hpp"

namespace rac::nnc {
namespace {

Eigen::VectorXd value(double a) { return Eigen::VectorXd::Constant(1, a); }
Eigen::VectorXd label(int k) {
  Eigen::VectorXd b = Eigen::VectorXd::Zero(2);
  b[k] = 1.0;
  return b;
}

FamParams cell_params() { return FamParams{}; }  // α 0.001, β 1, ρ̄_a 0.2, ρ_ab 0.7, ρ_b 0.9

TEST(NncFuzzyArtmap, MismatchRaisesVigilanceAndCommitsANewCategory) {
  FuzzyArtmap net(1, 2, 8, 2, cell_params());
  const auto first = net.train_one(value(0.2), label(0));
  EXPECT_EQ(first.status, TrainStatus::kNewCategory);
  // a = 0.4: node 0 wins (T = 0.8/1.001 > T_u = 1/2.001) and matches 0.8 >= 0.2, but maps to
  // label 0: match tracking lifts ρ_a to 0.801, node 0 is reset, the new node wins.
  const auto second = net.train_one(value(0.4), label(1));
  EXPECT_EQ(second.status, TrainStatus::kNewCategory);
  EXPECT_EQ(second.category_a, 1);
  EXPECT_EQ(second.category_b, 1);
  EXPECT_EQ(second.mismatches, 1);
  EXPECT_EQ(net.label_of(0), 0);
  EXPECT_EQ(net.label_of(1), 1);
}

TEST(NncFuzzyArtmap, MatchTrackingSkipsNodesBelowTheRaisedVigilance) {
  FuzzyArtmap net(1, 2, 8, 2, cell_params());
  (void)net.train_one(value(0.2), label(0));
  (void)net.train_one(value(0.4), label(1));
  // a = 0.5: node 1 (match 0.9, label 1) mismatches -> ρ_a = 0.901; node 0 (match 0.7) then
  // fails the raised vigilance although it carries the right label: a third node.
  const auto r = net.train_one(value(0.5), label(0));
  EXPECT_EQ(r.status, TrainStatus::kNewCategory);
  EXPECT_EQ(r.category_a, 2);
  EXPECT_EQ(r.mismatches, 1);
}

TEST(NncFuzzyArtmap, VigilanceReturnsToTheBaselineForEveryNewInput) {
  FuzzyArtmap net(1, 2, 8, 2, cell_params());
  (void)net.train_one(value(0.2), label(0));
  (void)net.train_one(value(0.4), label(1));
  (void)net.train_one(value(0.5), label(0));  // raised ρ_a to 0.901 inside its own search
  // a = 0.1 matches node 0 at 0.9: only below the raised 0.901, fine at the baseline 0.2.
  const auto r = net.train_one(value(0.1), label(0));
  EXPECT_EQ(r.status, TrainStatus::kResonated);
  EXPECT_EQ(r.category_a, 0);
  EXPECT_TRUE(r.changed);
  EXPECT_DOUBLE_EQ(net.art_a().weights(0)[0], 0.1);  // box grew to [0.1, 0.2]
  EXPECT_DOUBLE_EQ(net.art_a().weights(0)[1], 0.8);
}

TEST(NncFuzzyArtmap, VigilanceAboveOneShutsTheSearchDown) {
  FuzzyArtmap net(1, 2, 8, 2, cell_params());
  (void)net.train_one(value(0.2), label(0));
  const auto r = net.train_one(value(0.2), label(1));  // match 1 -> ρ_a = 1.001 > 1
  EXPECT_EQ(r.status, TrainStatus::kShutdown);
  EXPECT_EQ(r.category_a, -1);
  EXPECT_EQ(net.art_a().committed(), 1);
  EXPECT_EQ(net.predict(value(0.2)).category_b, 0);  // the old knowledge stands
}

TEST(NncFuzzyArtmap, ZeroEpsilonLetsAnEqualMatchCommitADuplicate) {
  FamParams p = cell_params();
  p.epsilon = 0.0;
  FuzzyArtmap net(1, 2, 8, 2, p);
  (void)net.train_one(value(0.2), label(0));
  const auto r = net.train_one(value(0.2), label(1));  // ρ_a = 1, the uncommitted node matches 1
  EXPECT_EQ(r.status, TrainStatus::kNewCategory);
}

TEST(NncFuzzyArtmap, PredictionTakesTheHighestChoiceAndLowestIndexOnTies) {
  FuzzyArtmap net(1, 2, 8, 2, cell_params());
  (void)net.train_one(value(0.2), label(0));
  (void)net.train_one(value(0.4), label(1));
  const auto tie = net.predict(value(0.3));  // overlap 0.9 with both, |w| = 1 both
  EXPECT_EQ(tie.status, PredictStatus::kPredicted);
  EXPECT_EQ(tie.category_a, 0);
  EXPECT_EQ(tie.category_b, 0);
  const auto nearer = net.predict(value(0.35));  // overlap 0.85 vs 0.95
  EXPECT_EQ(nearer.category_a, 1);
  EXPECT_EQ(nearer.category_b, 1);
}

TEST(NncFuzzyArtmap, NoPredictionWhenNoCategoryMeetsTheBaseline) {
  FamParams p = cell_params();
  p.rho_a = 0.9;
  FuzzyArtmap net(1, 2, 8, 2, p);
  EXPECT_EQ(net.predict(value(0.5)).status, PredictStatus::kNoPrediction);  // empty network
  (void)net.train_one(value(0.0), label(0));
  const auto far = net.predict(value(0.8));  // match 0.2 < 0.9; the uncommitted never predicts
  EXPECT_EQ(far.status, PredictStatus::kNoPrediction);
  EXPECT_EQ(far.category_a, -1);
  EXPECT_EQ(net.predict(value(0.05)).status, PredictStatus::kPredicted);  // match 0.95
}

TEST(NncFuzzyArtmap, ZeroMapVigilanceEmptiesAConflictingMap) {
  FamParams p = cell_params();
  p.rho_ab = 0.0;
  FuzzyArtmap net(1, 2, 8, 2, p);
  (void)net.train_one(value(0.2), label(0));
  const auto r = net.train_one(value(0.2), label(1));  // map match 0 >= 0: resonance
  EXPECT_EQ(r.status, TrainStatus::kResonated);
  EXPECT_TRUE(r.changed);
  EXPECT_EQ(net.label_of(0), FuzzyArtmap::kNoLabel);
  const auto none = net.predict(value(0.2));
  EXPECT_EQ(none.status, PredictStatus::kNoPrediction);
  EXPECT_EQ(none.category_a, 0);
}

TEST(NncFuzzyArtmap, EachMotionLikeOneHotLabelGetsItsOwnArtBCategory) {
  // 12 labels one-hot, complement coded: two labels match at 10/12 < ρ_b = 0.9.
  FuzzyArtmap net(1, 12, 32, 12, cell_params());
  for (int k = 0; k < 12; ++k) {
    Eigen::VectorXd b = Eigen::VectorXd::Zero(12);
    b[k] = 1.0;
    EXPECT_EQ(net.train_one(value(k / 12.0), b).category_b, k);
  }
  EXPECT_EQ(net.art_b().committed(), 12);
}

TEST(NncFuzzyArtmap, RepeatingAKnownPairIsStable) {
  FuzzyArtmap net(1, 2, 8, 2, cell_params());
  (void)net.train_one(value(0.2), label(0));
  const auto again = net.train_one(value(0.2), label(0));
  EXPECT_TRUE(again.stable());
}

TEST(NncFuzzyArtmap, CapacityFullIsReportedNotLearnt) {
  FuzzyArtmap net(1, 2, 1, 2, cell_params());
  (void)net.train_one(value(0.2), label(0));
  const auto r = net.train_one(value(0.9), label(1));
  EXPECT_EQ(r.status, TrainStatus::kCapacityFull);
}

TEST(NncFuzzyArtmap, RejectsBadInputsWithoutClampingOrLearning) {
  FuzzyArtmap net(2, 2, 8, 2, cell_params());
  Eigen::VectorXd a(2);
  a << 0.5, 1.2;
  auto r = net.train_one(a, label(0));
  EXPECT_EQ(r.status, TrainStatus::kInvalidInput);
  EXPECT_EQ(r.check.fault, InputFault::kAboveOne);
  EXPECT_EQ(r.check.index, 1);
  EXPECT_EQ(describe(r.check), "input value 2 is 1.2, above 1");
  a << -0.1, 0.5;
  EXPECT_EQ(net.train_one(a, label(0)).check.fault, InputFault::kBelowZero);
  a << std::numeric_limits<double>::quiet_NaN(), 0.5;
  EXPECT_EQ(net.predict(a).check.fault, InputFault::kNotFinite);
  EXPECT_EQ(net.predict(value(0.5)).check.fault, InputFault::kWrongDimension);
  EXPECT_EQ(net.train_one(Eigen::VectorXd::Constant(2, 0.5), value(1.0)).check.fault,
            InputFault::kWrongDimension);
  EXPECT_EQ(net.art_a().committed(), 0);
  EXPECT_EQ(net.art_b().committed(), 0);
  EXPECT_THROW(throw_if_bad(r.check, "test"), InputError);
}

TEST(NncFuzzyArtmap, ParametersAcceptTheirClosedRangesAndRejectTheRest) {
  FamParams p;
  p.rho_a = 0.0;
  p.rho_ab = 1.0;
  p.rho_b = 1.0;
  p.epsilon = 0.0;
  EXPECT_NO_THROW(validate(p));
  for (auto bad : {-0.1, 1.1}) {
    FamParams q;
    q.rho_a = bad;
    EXPECT_THROW(validate(q), ParameterError);
    q = FamParams{};
    q.rho_ab = bad;
    EXPECT_THROW(validate(q), ParameterError);
    q = FamParams{};
    q.rho_b = bad;
    EXPECT_THROW(validate(q), ParameterError);
  }
  FamParams q;
  q.epochs = 0;
  EXPECT_THROW(validate(q), ParameterError);
  q = FamParams{};
  q.alpha = 0.0;
  EXPECT_THROW(validate(q), ParameterError);
  q = FamParams{};
  q.beta = 0.0;
  EXPECT_THROW(validate(q), ParameterError);
}

TEST(NncFuzzyArtmap, SecondEpochRepairsWhatOnePassLeavesWrong) {
  // Pairs (0,B) (0.1,A) (0.5,A) (0.2,B), B = label 1. One pass (incremental training): the
  // A box grows to [0.1, 0.5] and the B box to [0, 0.2], so 0.1 now chooses the B box
  // (T = 0.8/0.801 > 0.6/0.601) and is mispredicted. The second epoch of a full retrain
  // presents (0.1, A) again: the B box mismatches, ρ_a = 0.801 rejects the A box (0.6), and a
  // third node [0.1] A is committed; every pair is then recalled.
  const double xs[] = {0.0, 0.1, 0.5, 0.2};
  const int labels[] = {1, 0, 0, 1};
  FuzzyArtmap one_pass(1, 2, 8, 2, cell_params());
  FuzzyArtmap two_epochs(1, 2, 8, 2, cell_params());
  for (int epoch = 0; epoch < 2; ++epoch) {
    for (int i = 0; i < 4; ++i) {
      if (epoch == 0) (void)one_pass.train_one(value(xs[i]), label(labels[i]));
      (void)two_epochs.train_one(value(xs[i]), label(labels[i]));
    }
  }
  EXPECT_EQ(one_pass.art_a().committed(), 2);
  EXPECT_EQ(two_epochs.art_a().committed(), 3);
  // ART_b nodes are numbered by first appearance: B (first seen) is node 0, A is node 1.
  EXPECT_EQ(one_pass.predict(value(0.1)).category_b, 0);    // B: wrong
  EXPECT_EQ(two_epochs.predict(value(0.1)).category_b, 1);  // A: right
  EXPECT_EQ(two_epochs.predict(value(0.1)).category_a, 2);
  for (int i = 0; i < 4; ++i) {
    EXPECT_EQ(two_epochs.predict(value(xs[i])).category_b, labels[i] == 1 ? 0 : 1) << xs[i];
  }
}

TEST(NncFuzzyArtmap, ClearForgetsEverything) {
  FuzzyArtmap net(1, 2, 8, 2, cell_params());
  (void)net.train_one(value(0.2), label(0));
  net.clear();
  EXPECT_EQ(net.art_a().committed(), 0);
  EXPECT_EQ(net.predict(value(0.2)).status, PredictStatus::kNoPrediction);
}

}  // namespace
}  // namespace rac::nnc
