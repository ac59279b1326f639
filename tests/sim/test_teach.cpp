// `cellsim teach`: the PKB formed in the simulated cell, read back in the NNC's format.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "io/sim/cell_config.hpp"
#include "io/sim/config_error.hpp"
#include "io/sim/teach_command.hpp"
#include "nnc/kb_file.hpp"
#include "nnc/motion.hpp"
#include "tests/support/temp_dir.hpp"

namespace rac::sim {
namespace {

std::vector<std::string> taught_motions(const std::string& parts, bool prime,
                                        nnc::KnowledgeBase* out) {
  rac::test::TempDir dir;
  TeachOptions o;
  o.config_dir = rac::test::source_dir() / "config";
  o.parts = parts;
  o.prime = prime;
  o.out = dir / "pkb.kb";
  std::ostringstream log;
  EXPECT_EQ(run_teach(o, log), 0);
  nnc::KnowledgeBase kb = nnc::load_knowledge_base(o.out);
  std::vector<std::string> motions;
  for (const auto& p : kb.pairs()) motions.emplace_back(nnc::to_string(p.motion));
  if (out != nullptr) *out = kb;
  return motions;
}

TEST(Teach, ChamferlessPartsGiveThe12PrimitivesAndThe4RimPairs) {
  nnc::KnowledgeBase kb;
  const auto motions = taught_motions("circular-chamferless", false, &kb);
  const std::vector<std::string> expected{"Z-",  "Z+",  "X-",  "X+",  "Y-", "Y+", "Rx-", "Rx+",
                                          "Ry-", "Ry+", "Rz-", "Rz+", "X-", "X+", "Y-",  "Y+"};
  EXPECT_EQ(motions, expected);
  // Each taught motion of a contact case moves the way the environment pushes (the sign
  // convention): the dominant component of the wall and twist patterns has the motion's sign.
  // The free-space tilts (8.2.2) are the other way round: the load's weight tips the peg
  // further, so its moment has the sign of the tilt and the rotation back is against it.
  for (std::size_t i = 2; i < 12; ++i) {
    const auto& p = kb.pairs()[i];
    const int component = static_cast<int>(p.motion) / 2;  // X± Y± Z± Rx± Ry± Rz± = fx..mz
    const bool plus = static_cast<int>(p.motion) % 2 == 0;
    const bool free_space_tilt = component == 3 || component == 4;
    EXPECT_EQ(p.pattern[component] > 0.5, plus != free_space_tilt) << i;
  }
  // Pressed DOFs reach the teach bound (cell.toml [teach] force_bound_lb) and stay below the
  // 15 lb limit; the tilts show only the weight's change (1.2 lb at 60 mm: < 2.83 lb·in, its
  // moment at 90 deg).
  const double bound = load_cell_config(rac::test::source_dir() / "config").teach.force_bound_lb;
  for (std::size_t i = 1; i < 12; ++i) {
    const auto& p = kb.pairs()[i];
    const int component = static_cast<int>(p.motion) / 2;
    const double value = std::abs(p.pattern[component] - 0.5) * 30.0;  // lb or lb·in
    if (component == 3 || component == 4) {
      EXPECT_GT(value, 0.0) << i;
      EXPECT_LT(value, 1.2 * 60.0 / 25.4) << i;
    } else {
      EXPECT_GE(value, bound - 0.1) << i;
      EXPECT_LT(value, 15.0) << i;
    }
  }
}

TEST(Teach, ChamferedPrimeAddsTheEightChamferPairs) {
  // Circular parts: with the wrist's compliance centre 150 mm up (cell.toml) the square peg's
  // flat edge rocks on the chamfer and its +Y edge case is moment-dominated (teach refuses it).
  const auto motions = taught_motions("circular-chamfered", true, nullptr);
  ASSERT_EQ(motions.size(), 20u);
  const std::vector<std::string> chamfer(motions.begin() + 12, motions.end());
  const std::vector<std::string> expected{"X-", "X+", "Y-", "Y+", "Rz-", "Rz+", "Rz-", "Rz+"};
  EXPECT_EQ(chamfer, expected);
}

TEST(Teach, PrimeNeedsChamferedParts) {
  rac::test::TempDir dir;
  TeachOptions o;
  o.config_dir = rac::test::source_dir() / "config";
  o.parts = "square-chamferless";
  o.prime = true;
  o.out = dir / "x.kb";
  std::ostringstream log;
  EXPECT_THROW(run_teach(o, log), ConfigError);
}

}  // namespace
}  // namespace rac::sim
