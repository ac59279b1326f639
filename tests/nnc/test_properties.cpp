// Properties of Fuzzy ARTMAP on random data (fixed seeds, so every run checks the same cases).
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "nnc/complement_code.hpp"
#include "nnc/fuzzy_artmap.hpp"

namespace rac::nnc {
namespace {

struct DataSet {
  Eigen::MatrixXd a;  // features x rows
  Eigen::MatrixXd b;  // labels x rows, one-hot
};

/// Points in [0,1]^4 labelled by quadrant of (x0, x1); points within 0.02 of a boundary are
/// dropped so that no two rows of different labels nearly coincide (a consistent set).
DataSet quadrant_set(unsigned seed, int rows) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  DataSet d{Eigen::MatrixXd(4, rows), Eigen::MatrixXd::Zero(4, rows)};
  for (int r = 0; r < rows;) {
    Eigen::Vector4d x(u(rng), u(rng), u(rng), u(rng));
    if (std::abs(x[0] - 0.5) < 0.02 || std::abs(x[1] - 0.5) < 0.02) continue;
    d.a.col(r) = x;
    d.b((x[0] > 0.5 ? 1 : 0) + (x[1] > 0.5 ? 2 : 0), r) = 1.0;
    ++r;
  }
  return d;
}

Eigen::Index label_of_column(const Eigen::MatrixXd& b, Eigen::Index r) {
  Eigen::Index k = 0;
  b.col(r).maxCoeff(&k);
  return k;
}

class NncFamProperty : public ::testing::TestWithParam<unsigned> {};

TEST_P(NncFamProperty, TrainedToConvergencePredictsEveryTrainingRow) {
  const DataSet d = quadrant_set(GetParam(), 150);
  FamParams p;  // β = 1
  FuzzyArtmap net(4, 4, 150 * 60, 4, p);
  bool converged = false;
  for (int epoch = 0; epoch < 60 && !converged; ++epoch) {
    converged = !net.train_epoch(d.a, d.b).changed;
  }
  ASSERT_TRUE(converged);
  for (Eigen::Index r = 0; r < d.a.cols(); ++r) {
    const Prediction pred = net.predict(d.a.col(r));
    ASSERT_TRUE(pred.ok()) << "row " << r;
    // ART_b nodes are numbered by first appearance; a node's prototype is its one-hot label.
    Eigen::Index predicted_label = 0;
    net.art_b().weights(pred.category_b).head(4).maxCoeff(&predicted_label);
    EXPECT_EQ(predicted_label, label_of_column(d.b, r)) << "row " << r;
  }
}

TEST_P(NncFamProperty, WeightsNeverIncrease) {
  const DataSet d = quadrant_set(GetParam(), 120);
  FamParams p;
  p.beta = 0.4;  // slow recode makes the updates partial
  FuzzyArtmap net(4, 4, 120 * 3, 4, p);
  for (int epoch = 0; epoch < 3; ++epoch) {
    for (Eigen::Index r = 0; r < d.a.cols(); ++r) {
      const Eigen::Index before_nodes = net.art_a().committed();
      Eigen::MatrixXd before(8, before_nodes);
      for (Eigen::Index j = 0; j < before_nodes; ++j) before.col(j) = net.art_a().weights(j);
      (void)net.train_one(d.a.col(r), d.b.col(r));
      for (Eigen::Index j = 0; j < before_nodes; ++j) {
        ASSERT_TRUE(
            (Eigen::VectorXd(net.art_a().weights(j)).array() <= before.col(j).array()).all())
            << "node " << j << " grew at row " << r;
      }
    }
  }
}

TEST_P(NncFamProperty, FastLearningBoxesContainEveryInputTheyCoded) {
  const DataSet d = quadrant_set(GetParam(), 150);
  FuzzyArtmap net(4, 4, 150 * 2, 4, FamParams{});
  std::vector<std::pair<Eigen::Index, Eigen::Index>> coded;  // (node, row)
  for (int epoch = 0; epoch < 2; ++epoch) {
    for (Eigen::Index r = 0; r < d.a.cols(); ++r) {
      const TrainResult t = net.train_one(d.a.col(r), d.b.col(r));
      if (t.category_a >= 0) coded.emplace_back(t.category_a, r);
    }
  }
  ASSERT_FALSE(coded.empty());
  Eigen::VectorXd input(8);
  for (const auto& [node, row] : coded) {
    complement_code(d.a.col(row), input);
    // w = (u, 1 - v) <= I = (x, 1 - x)  <=>  u <= x <= v
    EXPECT_TRUE((Eigen::VectorXd(net.art_a().weights(node)).array() <= input.array()).all())
        << "node " << node << " row " << row;
  }
}

TEST_P(NncFamProperty, SameInputsOrderAndParametersGiveTheSameBytes) {
  const DataSet d = quadrant_set(GetParam(), 100);
  FamParams p;
  p.beta = 0.7;
  FuzzyArtmap first(4, 4, 300, 4, p);
  FuzzyArtmap second(4, 4, 300, 4, p);
  for (int epoch = 0; epoch < 2; ++epoch) {
    (void)first.train_epoch(d.a, d.b);
    (void)second.train_epoch(d.a, d.b);
  }
  // A used network, cleared and retrained, must land on the same bytes too.
  second.clear();
  for (int epoch = 0; epoch < 2; ++epoch) (void)second.train_epoch(d.a, d.b);
  ASSERT_EQ(first.art_a().committed(), second.art_a().committed());
  for (Eigen::Index j = 0; j < first.art_a().committed(); ++j) {
    const Eigen::VectorXd w1 = first.art_a().weights(j);
    const Eigen::VectorXd w2 = second.art_a().weights(j);
    EXPECT_EQ(std::memcmp(w1.data(), w2.data(), sizeof(double) * 8), 0) << "node " << j;
    EXPECT_EQ(first.label_of(j), second.label_of(j));
  }
}

INSTANTIATE_TEST_SUITE_P(Seeds, NncFamProperty, ::testing::Values(1u, 7u, 2026u));

}  // namespace
}  // namespace rac::nnc
