// Primitive motions and F/T scaling.
#include <gtest/gtest.h>

#include <limits>

#include "nnc/errors.hpp"
#include "nnc/ft_scaling.hpp"
#include "nnc/motion.hpp"

namespace rac::nnc {
namespace {

TEST(NncMotion, NamesParseBackAndUnknownNamesAreRefused) {
  for (const Motion m : kAllMotions) EXPECT_EQ(parse_motion(to_string(m)), m);
  EXPECT_EQ(to_string(Motion::kRzMinus), "Rz-");
  EXPECT_EQ(to_string(Motion::kXPlus), "X+");
  EXPECT_FALSE(parse_motion("rz-"));
  EXPECT_FALSE(parse_motion("X"));
  EXPECT_FALSE(parse_motion(""));
}

TEST(NncMotion, AxisSignAndOpposite) {
  EXPECT_EQ(axis_of(Motion::kYMinus), 1);
  EXPECT_EQ(sign_of(Motion::kYMinus), -1);
  EXPECT_EQ(axis_of(Motion::kRzPlus), 5);
  EXPECT_EQ(sign_of(Motion::kRzPlus), +1);
  EXPECT_EQ(motion_for(3, -1), Motion::kRxMinus);
  EXPECT_EQ(opposite(Motion::kZPlus), Motion::kZMinus);
  EXPECT_TRUE(is_along_insertion_axis(Motion::kZMinus));
  EXPECT_FALSE(is_along_insertion_axis(Motion::kRzMinus));  // about Z, not along it
  EXPECT_EQ(kInsertionMotion, Motion::kZMinus);
  EXPECT_TRUE(is_linear(Motion::kZPlus));
  EXPECT_FALSE(is_linear(Motion::kRxPlus));
}

TEST(NncMotion, IncrementsAreSixVectorsInMillimetresAndDegrees) {
  const MotionIncrements sizes;  // 0.4 mm, 0.2 deg
  const auto x = increment_of(Motion::kXMinus, sizes);
  EXPECT_DOUBLE_EQ(x[0], -0.4);
  EXPECT_DOUBLE_EQ(x.tail<5>().norm(), 0.0);
  const auto rz = increment_of(Motion::kRzPlus, sizes);
  EXPECT_DOUBLE_EQ(rz[5], 0.2);
  EXPECT_DOUBLE_EQ(rz.head<5>().norm(), 0.0);
  EXPECT_THROW(validate(MotionIncrements{0.0, 0.2}), ParameterError);
  EXPECT_THROW(validate(MotionIncrements{0.4, -1.0}), ParameterError);
}

TEST(NncFtScaling, ZeroIsHalfAndFullScaleIsTheEnds) {
  const FtScaling s;
  Wrench w;
  w << 0, 15, -15, 7.5, -7.5, 3;
  const ScaledPattern p = s.scale(w);
  EXPECT_TRUE(p.finite);
  EXPECT_FALSE(p.clamped());
  EXPECT_DOUBLE_EQ(p.values[0], 0.5);
  EXPECT_DOUBLE_EQ(p.values[1], 1.0);
  EXPECT_DOUBLE_EQ(p.values[2], 0.0);
  EXPECT_DOUBLE_EQ(p.values[3], 0.75);
  EXPECT_DOUBLE_EQ(p.values[4], 0.25);
  EXPECT_DOUBLE_EQ(p.values[5], 0.6);
  EXPECT_TRUE(s.unscale(p.values).isApprox(w));
}

TEST(NncFtScaling, BeyondFullScaleIsClampedAndFlaggedPerAxis) {
  FtScaling s;
  s.full_scale[3] = 30.0;  // configurable per axis
  Wrench w;
  w << 20, 0, -16, 20, 0, 0;
  const ScaledPattern p = s.scale(w);
  EXPECT_EQ(p.clamped_mask, 0b000101);  // fx and fz; mx fits its 30 lb·in scale
  EXPECT_DOUBLE_EQ(p.values[0], 1.0);
  EXPECT_DOUBLE_EQ(p.values[2], 0.0);
  EXPECT_DOUBLE_EQ(p.values[3], 0.5 + 20.0 / 60.0);
}

TEST(NncFtScaling, NonFiniteReadingsAreFlaggedNotScaled) {
  Wrench w = Wrench::Zero();
  w[4] = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(FtScaling{}.scale(w).finite);
}

TEST(NncFtScaling, FullScaleMustBePositive) {
  FtScaling s;
  s.full_scale[5] = 0.0;
  EXPECT_THROW(validate(s), ParameterError);
}

}  // namespace
}  // namespace rac::nnc
