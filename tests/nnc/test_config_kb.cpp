// The shipped knowledge bases in config/kb: they load, match the BRIEF derivation, and the
// cell's network recalls every one of their pairs.
#include <gtest/gtest.h>

#include "nnc/controller.hpp"
#include "nnc/derived_pkb.hpp"
#include "nnc/kb_file.hpp"
#include "tests/support/temp_dir.hpp"

namespace rac::nnc {
namespace {

struct Shipped {
  const char* file;
  PkbKind kind;
  std::size_t pairs;
};

class ConfigKb : public ::testing::TestWithParam<Shipped> {};

TEST_P(ConfigKb, LoadsEqualsTheDerivationAndIsRecalled) {
  const Shipped s = GetParam();
  const KnowledgeBase kb = load_knowledge_base(test::source_dir() / "config/kb" / s.file);
  EXPECT_EQ(kb.size(), s.pairs);
  EXPECT_EQ(kb.pkb_size(), s.pairs);
  EXPECT_TRUE(kb == derived_pkb(s.kind))
      << "regenerate with: rac-nnc kb derive " << to_string(s.kind) << " config/kb/" << s.file;
  NncController nnc(LearningProfile{}, kb.scaling(), kb);
  for (const KbPair& pair : kb.pairs()) {
    EXPECT_EQ(nnc.classify(pair.pattern).motion, pair.motion);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, ConfigKb,
    ::testing::Values(Shipped{"pkb_chamfered.csv", PkbKind::kChamfered, 12},
                      Shipped{"pkb_chamferless.csv", PkbKind::kChamferless, 16},
                      Shipped{"pkb_chamfer_prime.csv", PkbKind::kChamferPrime, 20}));

TEST(ConfigKb, DerivedPrimitivesFollowTheSignConvention) {
  const KnowledgeBase kb = derived_pkb(PkbKind::kChamfered);
  const FtScaling s;
  for (const KbPair& pair : kb.pairs()) {
    const Wrench w = s.unscale(pair.pattern);
    if (w.isZero(1e-12)) {
      EXPECT_EQ(pair.motion, Motion::kZMinus);  // free space: keep descending
      continue;
    }
    Eigen::Index axis = 0;
    w.cwiseAbs().maxCoeff(&axis);  // the dominant component
    EXPECT_EQ(axis_of(pair.motion), axis);
    EXPECT_EQ(sign_of(pair.motion), w[axis] > 0 ? 1 : -1);  // move the way the push goes
  }
}

}  // namespace
}  // namespace rac::nnc
