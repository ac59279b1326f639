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

class NncConfigKb : public ::testing::TestWithParam<Shipped> {};

TEST_P(NncConfigKb, LoadsEqualsTheDerivationAndIsRecalled) {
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

TEST_P(NncConfigKb, FullRetrainAndIncrementalTrainingBuildTheSameNetworkOnThePkb) {
  // On the derived PKBs every pair commits its own category in the first epoch, so the second
  // epoch of a full retrain changes nothing: both ways give bit-identical weights.
  const KnowledgeBase kb = derived_pkb(GetParam().kind);
  MotionNetwork full(FamParams{}, 64);
  MotionNetwork incremental(FamParams{}, 64);
  const RebuildReport report = full.rebuild(kb.pairs());
  for (const KbPair& pair : kb.pairs()) (void)incremental.train(pair.pattern, pair.motion);
  EXPECT_TRUE(report.converged);
  ASSERT_EQ(full.categories(), static_cast<Eigen::Index>(kb.size()));
  ASSERT_EQ(incremental.categories(), full.categories());
  for (Eigen::Index j = 0; j < full.categories(); ++j) {
    EXPECT_EQ(Eigen::VectorXd(full.artmap().art_a().weights(j)),
              Eigen::VectorXd(incremental.artmap().art_a().weights(j)));
    EXPECT_EQ(full.artmap().art_a().weight_norm(j), incremental.artmap().art_a().weight_norm(j));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, NncConfigKb,
    ::testing::Values(Shipped{"pkb_chamfered.csv", PkbKind::kChamfered, 12},
                      Shipped{"pkb_chamferless.csv", PkbKind::kChamferless, 16},
                      Shipped{"pkb_chamfer_prime.csv", PkbKind::kChamferPrime, 20}));

TEST(NncConfigKb, DerivedPrimitivesFollowTheSignConvention) {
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
