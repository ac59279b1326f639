// ART-1 (fast learning) on 4-bit patterns with L = 2, checked on paper.
#include <gtest/gtest.h>

#include "nnc/art1.hpp"
#include "nnc/errors.hpp"

namespace rac::nnc {
namespace {

Eigen::VectorXd bits(std::initializer_list<double> v) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (const double x : v) out[i++] = x;
  return out;
}

TEST(NncArt1, FirstPatternCommitsItsTemplate) {
  Art1 net(4, 4, 2.0);
  const auto r = net.train_one(bits({1, 1, 0, 0}), 0.5);
  EXPECT_EQ(r.status, Art1Status::kNewCategory);
  EXPECT_EQ(r.category, 0);
  EXPECT_EQ(Eigen::VectorXd(net.template_of(0)), bits({1, 1, 0, 0}));
}

TEST(NncArt1, SupersetResonatesAtLowVigilanceWithoutChangingTheTemplate) {
  Art1 net(4, 4, 2.0);
  (void)net.train_one(bits({1, 1, 0, 0}), 0.5);
  // I = 1110: T0 = 2·2/(1+2) = 1.33 > T_u = 2·3/(1+4) = 1.2; match 2/3 >= 0.5.
  const auto r = net.train_one(bits({1, 1, 1, 0}), 0.5);
  EXPECT_EQ(r.status, Art1Status::kResonated);
  EXPECT_EQ(r.category, 0);
  EXPECT_FALSE(r.changed);
  EXPECT_EQ(Eigen::VectorXd(net.template_of(0)), bits({1, 1, 0, 0}));
}

TEST(NncArt1, HighVigilanceResetsAndCommitsANewNode) {
  Art1 net(4, 4, 2.0);
  (void)net.train_one(bits({1, 1, 0, 0}), 0.7);
  const auto r = net.train_one(bits({1, 1, 1, 0}), 0.7);  // match 2/3 < 0.7
  EXPECT_EQ(r.status, Art1Status::kNewCategory);
  EXPECT_EQ(r.category, 1);
}

TEST(NncArt1, ChoiceFavoursTheTemplateWithTheBestWeightedOverlap) {
  Art1 net(4, 4, 2.0);
  (void)net.train_one(bits({1, 1, 0, 0}), 0.7);
  (void)net.train_one(bits({1, 1, 1, 0}), 0.7);
  // I = 0110: T0 = 2·1/3 = 0.67, T1 = 2·2/4 = 1.0, T_u = 2·2/5 = 0.8 -> node 1, match 1.
  const auto r = net.train_one(bits({0, 1, 1, 0}), 0.5);
  EXPECT_EQ(r.status, Art1Status::kResonated);
  EXPECT_EQ(r.category, 1);
  EXPECT_TRUE(r.changed);
  EXPECT_EQ(Eigen::VectorXd(net.template_of(1)), bits({0, 1, 1, 0}));  // z <- I ∩ z
}

TEST(NncArt1, DisjointPatternGoesToTheUncommittedNode) {
  Art1 net(4, 4, 2.0);
  (void)net.train_one(bits({1, 1, 0, 0}), 0.0);
  const auto r = net.train_one(bits({0, 0, 1, 1}), 0.0);  // T0 = 0 < T_u even at ρ = 0
  EXPECT_EQ(r.status, Art1Status::kNewCategory);
}

TEST(NncArt1, TiesGoToTheLowestIndex) {
  Art1 net(4, 4, 2.0);
  (void)net.train_one(bits({1, 0, 0, 0}), 1.0);
  (void)net.train_one(bits({0, 1, 0, 0}), 1.0);
  const auto r = net.train_one(bits({1, 1, 0, 0}), 0.5);  // T0 = T1 = 1.0 > T_u = 0.8
  EXPECT_EQ(r.category, 0);
}

TEST(NncArt1, CapacityFullAndBadInputsAreReported) {
  Art1 net(4, 1, 2.0);
  (void)net.train_one(bits({1, 0, 0, 0}), 1.0);
  EXPECT_EQ(net.train_one(bits({0, 1, 0, 0}), 1.0).status, Art1Status::kCapacityFull);
  EXPECT_EQ(net.train_one(bits({0, 0.5, 0, 0}), 1.0).check.fault, InputFault::kNotBinary);
  EXPECT_EQ(net.train_one(bits({0, 0, 0, 0}), 1.0).check.fault, InputFault::kEmpty);
  EXPECT_EQ(net.train_one(bits({1, 0}), 1.0).check.fault, InputFault::kWrongDimension);
}

TEST(NncArt1, RejectsParametersOutOfRange) {
  EXPECT_THROW(Art1(4, 4, 1.0), ParameterError);
  EXPECT_THROW(Art1(0, 4, 2.0), ParameterError);
  EXPECT_THROW(validate_art1_vigilance(1.01), ParameterError);
  EXPECT_NO_THROW(validate_art1_vigilance(0.0));
  EXPECT_NO_THROW(validate_art1_vigilance(1.0));
}

}  // namespace
}  // namespace rac::nnc
