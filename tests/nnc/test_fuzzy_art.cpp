// Fuzzy ART equations on vectors small enough to check on paper (α = 0.5, M = 2).
#include <gtest/gtest.h>

#include <algorithm>
#include <vector>

#include "nnc/complement_code.hpp"
#include "nnc/errors.hpp"
#include "nnc/fuzzy_art.hpp"

namespace rac::nnc {
namespace {

Eigen::VectorXd coded(double x0, double x1) {
  Eigen::VectorXd x(2);
  x << x0, x1;
  Eigen::VectorXd out(4);
  complement_code(x, out);
  return out;
}

TEST(NncFuzzyArt, ComplementCodingAppendsOneMinusX) {
  const Eigen::VectorXd i = coded(0.2, 0.6);
  EXPECT_DOUBLE_EQ(i[0], 0.2);
  EXPECT_DOUBLE_EQ(i[1], 0.6);
  EXPECT_DOUBLE_EQ(i[2], 0.8);
  EXPECT_DOUBLE_EQ(i[3], 0.4);
  EXPECT_DOUBLE_EQ(i.sum(), 2.0);  // |I| = M
}

TEST(NncFuzzyArt, UncommittedChoiceIsMOverAlphaPlusTwoM) {
  const FuzzyArt art(2, 4, 0.5, 1.0);
  EXPECT_DOUBLE_EQ(art.uncommitted_choice(), 2.0 / 4.5);
}

TEST(NncFuzzyArt, FirstInputCommitsANodeThatCopiesIt) {
  FuzzyArt art(2, 4, 0.5, 0.3);  // β < 1 still commits fast: w = I
  const Eigen::VectorXd i = coded(0.2, 0.6);
  const auto out = art.present(i, 0.9);
  EXPECT_EQ(out.node, 0);
  EXPECT_TRUE(out.committed);
  EXPECT_EQ(art.committed(), 1);
  EXPECT_EQ(Eigen::VectorXd(art.weights(0)), i);
  EXPECT_DOUBLE_EQ(art.weight_norm(0), 2.0);
}

TEST(NncFuzzyArt, ChoiceAndMatchFollowThePaper) {
  FuzzyArt art(2, 4, 0.5, 1.0);
  const Eigen::VectorXd first = coded(0.2, 0.6);
  (void)art.present(first, 0.0);
  const Eigen::VectorXd second = coded(0.4, 0.5);  // I ∧ w0 = (0.2, 0.5, 0.6, 0.4), |.| = 1.7
  art.begin_search(second);
  EXPECT_DOUBLE_EQ(art.choice(0), 1.7 / (0.5 + 2.0));
  EXPECT_DOUBLE_EQ(art.match(0), 1.7 / 2.0);
  EXPECT_EQ(art.next_choice(), 0);  // 0.68 beats T_u = 0.444
}

TEST(NncFuzzyArt, FastLearningTakesTheFuzzyAnd) {
  FuzzyArt art(2, 4, 0.5, 1.0);
  const Eigen::VectorXd first = coded(0.2, 0.6);
  (void)art.present(first, 0.0);
  const Eigen::VectorXd second = coded(0.4, 0.5);
  const auto out = art.present(second, 0.8);  // match 0.85 >= 0.8: resonance
  EXPECT_EQ(out.node, 0);
  EXPECT_FALSE(out.committed);
  EXPECT_TRUE(out.changed);
  Eigen::VectorXd expected(4);
  expected << 0.2, 0.5, 0.6, 0.4;
  EXPECT_TRUE(Eigen::VectorXd(art.weights(0)).isApprox(expected));
  EXPECT_DOUBLE_EQ(art.weight_norm(0), 1.7);
}

TEST(NncFuzzyArt, SlowRecodeMixesOldAndNewWeights) {
  FuzzyArt art(2, 4, 0.5, 0.5);
  const Eigen::VectorXd first = coded(0.2, 0.6);
  (void)art.present(first, 0.0);
  const Eigen::VectorXd second = coded(0.4, 0.5);
  (void)art.present(second, 0.8);
  Eigen::VectorXd expected(4);  // 0.5 (0.2 0.5 0.6 0.4) + 0.5 (0.2 0.6 0.8 0.4)
  expected << 0.2, 0.55, 0.7, 0.4;
  EXPECT_TRUE(Eigen::VectorXd(art.weights(0)).isApprox(expected));
  EXPECT_NEAR(art.weight_norm(0), 1.85, 1e-12);
}

TEST(NncFuzzyArt, VigilanceFailureResetsAndCommitsANewNode) {
  FuzzyArt art(2, 4, 0.5, 1.0);
  const Eigen::VectorXd first = coded(0.2, 0.6);
  (void)art.present(first, 0.0);
  const Eigen::VectorXd second = coded(0.4, 0.5);
  const auto out = art.present(second, 0.9);  // match 0.85 < 0.9
  EXPECT_EQ(out.node, 1);
  EXPECT_TRUE(out.committed);
  EXPECT_EQ(Eigen::VectorXd(art.weights(0)), first);  // untouched
}

TEST(NncFuzzyArt, TiesGoToTheLowestIndex) {
  FuzzyArt art(2, 4, 0.5, 1.0);
  const Eigen::VectorXd left = coded(0.2, 0.5);
  const Eigen::VectorXd right = coded(0.8, 0.5);
  (void)art.present(left, 1.0);
  (void)art.present(right, 1.0);
  ASSERT_EQ(art.committed(), 2);
  const Eigen::VectorXd middle = coded(0.5, 0.5);  // overlap 1.7 with both, |w| = 2 both
  art.begin_search(middle);
  EXPECT_DOUBLE_EQ(art.choice(0), art.choice(1));
  EXPECT_EQ(art.next_choice(), 0);
  art.reset(0);
  EXPECT_EQ(art.next_choice(), 1);
}

TEST(NncFuzzyArt, UncommittedNodeCanWinBeforeEveryCommittedNodeIsReset) {
  FuzzyArt art(2, 4, 0.5, 1.0);
  const Eigen::VectorXd first = coded(0.2, 0.6);
  (void)art.present(first, 0.0);
  const Eigen::VectorXd far = coded(0.9, 0.1);  // overlap 0.8, T0 = 0.32 < T_u = 0.444
  art.begin_search(far);
  EXPECT_DOUBLE_EQ(art.choice(0), 0.8 / 2.5);
  EXPECT_EQ(art.next_choice(), FuzzyArt::kUncommitted);
  const auto out = art.present(far, 0.0);  // even with ρ = 0 the new node wins
  EXPECT_TRUE(out.committed);
  EXPECT_EQ(out.node, 1);
}

TEST(NncFuzzyArt, LongSearchesVisitNodesInStrictChoiceOrder) {
  // 40 committed nodes; walking the whole search (reset after reset, through the heap) must
  // give exactly the order of a sort by (T_j descending, index ascending), with the
  // uncommitted node where T_u first beats the rest.
  FuzzyArt art(2, 64, 0.01, 1.0);
  for (int k = 0; k < 40; ++k) {
    const Eigen::VectorXd i = coded((k * 37 % 40) / 40.0, (k * 11 % 40) / 40.0);
    (void)art.present(i, 1.0);
  }
  ASSERT_EQ(art.committed(), 40);
  const Eigen::VectorXd probe = coded(0.31, 0.77);
  art.begin_search(probe);
  std::vector<Eigen::Index> expected(40);
  for (Eigen::Index j = 0; j < 40; ++j) expected[static_cast<std::size_t>(j)] = j;
  std::sort(expected.begin(), expected.end(), [&](Eigen::Index a, Eigen::Index b) {
    return art.choice(a) > art.choice(b) || (art.choice(a) == art.choice(b) && a < b);
  });
  int visited = 0;
  for (const Eigen::Index j : expected) {
    if (art.choice(j) < art.uncommitted_choice()) {
      EXPECT_EQ(art.next_choice(), FuzzyArt::kUncommitted);
      break;
    }
    ASSERT_EQ(art.next_choice(), j);
    art.reset(j);
    ++visited;
  }
  EXPECT_GT(visited, 10);  // the heap, not only the first linear scan, was exercised
}

TEST(NncFuzzyArt, BestMatchIsTheHighestChoiceMeetingVigilance) {
  FuzzyArt art(2, 4, 0.5, 1.0);
  const Eigen::VectorXd first = coded(0.2, 0.6);
  const Eigen::VectorXd second = coded(0.9, 0.1);
  (void)art.present(first, 1.0);
  (void)art.present(second, 1.0);
  const Eigen::VectorXd probe = coded(0.4, 0.5);  // overlaps 1.7 (match 0.85) and 1.1 (0.55)
  EXPECT_EQ(art.best_match(probe, 0.5), 0);
  EXPECT_EQ(art.best_match(probe, 0.85), 0);
  EXPECT_EQ(art.best_match(probe, 0.86), FuzzyArt::kNone);
}

TEST(NncFuzzyArt, FullModuleReportsNoNode) {
  FuzzyArt art(2, 1, 0.5, 1.0);
  const Eigen::VectorXd first = coded(0.2, 0.6);
  (void)art.present(first, 1.0);
  const Eigen::VectorXd other = coded(0.9, 0.1);
  const auto out = art.present(other, 1.0);
  EXPECT_EQ(out.node, FuzzyArt::kNone);
  EXPECT_EQ(art.committed(), 1);
}

TEST(NncFuzzyArt, RejectsParametersOutOfRange) {
  EXPECT_THROW(FuzzyArt(0, 4, 0.5, 1.0), ParameterError);
  EXPECT_THROW(FuzzyArt(2, 0, 0.5, 1.0), ParameterError);
  EXPECT_THROW(FuzzyArt(2, 4, 0.0, 1.0), ParameterError);
  EXPECT_THROW(FuzzyArt(2, 4, 0.5, 0.0), ParameterError);
  EXPECT_THROW(FuzzyArt(2, 4, 0.5, 1.5), ParameterError);
}

}  // namespace
}  // namespace rac::nnc
