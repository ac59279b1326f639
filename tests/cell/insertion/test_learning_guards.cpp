// The learning guards: each one vetoes exactly the credit it names and nothing else.
#include <gtest/gtest.h>

#include "nnc/wrench.hpp"
#include "rt/cell/insertion/contact_cues.hpp"
#include "rt/cell/insertion/learning_guards.hpp"

namespace rac::cell {
namespace {

using nnc::wrench_of;

using nnc::Motion;

SteadyReading reading(double fx, double fy, double fz, double mx = 0, double my = 0) {
  SteadyReading r;
  r.wrench << fx, fy, fz, mx, my, 0;
  return r;
}

LearningGuards all_on() {
  LearningGuards g;
  g.reject_contact_loss = true;
  g.reject_lift = true;
  g.min_f_before_lb = 1.0;
  g.consistent_direction = true;
  g.prune_duplicates_distance = 0.05;
  g.reject_reversal = true;
  return g;
}

struct Step {
  SteadyReading before = reading(3, 0, 4);  // a push from the -X side while pressing
  Motion motion = Motion::kXPlus;           // away from it
  SteadyReading after = reading(1, 0, 1);
  Pose pose_before = Pose::Zero();
  Pose pose_after = (Pose() << 0.4, 0, 0, 0, 0, 0).finished();
  std::optional<Motion> previous_lateral;
};

GuardVerdict check(const LearningGuards& g, const Step& s,
                   const nnc::KnowledgeBase& kb = nnc::KnowledgeBase()) {
  InsertionConfig insertion;
  insertion.free_space_lb = 0.5;
  return check_guards(g, insertion, s.before, s.motion, s.after, s.pose_before, s.pose_after, kb,
                      s.previous_lateral);
}

TEST(LearningGuards, AGenuineReliefIsCredited) {
  const GuardVerdict v = check(all_on(), Step{});
  EXPECT_TRUE(v.allows) << v.reason;
}

TEST(LearningGuards, EveryGuardVetoesItsOwnCaseWithItsReason) {
  const LearningGuards g = all_on();
  Step lost;
  lost.after = reading(0.1, 0, 0.1);
  EXPECT_EQ(check(g, lost).reason, "guard: contact lost, not relieved");

  Step lift;
  lift.pose_after[2] = 0.2;  // the X step leaked into Z and raised the tip
  EXPECT_EQ(check(g, lift).reason, "guard: the step lifted the tip");

  Step faint;
  faint.before = reading(0.5, 0, 0.5);
  faint.after = reading(0.5, 0, 0.5);  // still in contact: only the noise floor can veto
  EXPECT_EQ(check(g, faint).reason, "guard: F_before below the noise floor");

  Step toward;
  toward.motion = Motion::kXMinus;  // into the push
  EXPECT_EQ(check(g, toward).reason, "guard: motion not away from the contact");

  Step back;
  back.before = reading(-3, 0, 4);  // now the push comes from +X: X- is away from it...
  back.motion = Motion::kXMinus;
  back.previous_lateral = Motion::kXPlus;  // ...but it undoes our own last X+ step
  EXPECT_EQ(check(g, back).reason, "guard: reverses the last lateral move (crossed the axis)");
}

TEST(LearningGuards, AReversalOnTheOtherAxisOrTheSameDirectionIsNoReversal) {
  const LearningGuards g = all_on();
  Step same;
  same.previous_lateral = Motion::kXPlus;
  EXPECT_TRUE(check(g, same).allows);
  Step other_axis;
  other_axis.previous_lateral = Motion::kYMinus;
  EXPECT_TRUE(check(g, other_axis).allows);
}

TEST(LearningGuards, ADuplicateOfAKnownPairIsNotLearntAgain) {
  nnc::KnowledgeBase kb;
  const Step s;
  kb.add_primitive(kb.scaling().scale(s.before.wrench).values, Motion::kXPlus);
  EXPECT_EQ(check(all_on(), s, kb).reason, "guard: duplicate of a known pair");
  nnc::KnowledgeBase other;
  other.add_primitive(other.scaling().scale(s.before.wrench).values, Motion::kYPlus);
  EXPECT_TRUE(check(all_on(), s, other).allows) << "the same pattern with another motion";
}

TEST(LearningGuards, TheOriginalProfileHasNoGuards) {
  Step lost;
  lost.after = reading(0, 0, 0);
  lost.motion = Motion::kXMinus;
  lost.previous_lateral = Motion::kXPlus;
  EXPECT_TRUE(check(LearningGuards{}, lost).allows);
}

}  // namespace
}  // namespace rac::cell

namespace rac::cell {
namespace {

TEST(ContactCues, ReliefMovesAwayFromTheLargerLateralPush) {
  EXPECT_EQ(lateral_relief(wrench_of(3, 1, 4)), nnc::Motion::kXPlus);  // chamfer on the -X side
  EXPECT_EQ(lateral_relief(wrench_of(-1, -3, 4)), nnc::Motion::kYMinus);
  EXPECT_EQ(lateral_relief(wrench_of(0.8, 0, 0.5)), std::nullopt) << "below 1 lb: too weak";
  EXPECT_EQ(lateral_relief(wrench_of(1.2, 0, 6)), std::nullopt) << "below 0.3 fz: sliding friction";
}

TEST(ContactCues, AFlatFaceGivesNoCueButAnEdgeOrAChamferDoes) {
  EXPECT_FALSE(has_lateral_cue(wrench_of(0.5, 0.3, 3), 1.0, 0.5));  // pressing on the face
  EXPECT_TRUE(has_lateral_cue(wrench_of(2, 0, 3), 1.0, 0.5));       // the chamfer pushes sideways
  EXPECT_TRUE(has_lateral_cue(wrench_of(0, 0, 3, 0, 2.5), 1.0, 0.5));  // the rim: a moment only
}

TEST(ContactCues, DirectionFollowsTheForceOrTheRimMoment) {
  EXPECT_TRUE(moves_with_the_cue(nnc::Motion::kXPlus, wrench_of(2, 0, 3)));
  EXPECT_FALSE(moves_with_the_cue(nnc::Motion::kXMinus, wrench_of(2, 0, 3)));
  EXPECT_TRUE(
      moves_with_the_cue(nnc::Motion::kYPlus, wrench_of(0, 0, 3, -1, 0)));  // mx < 0: hole at +Y
  EXPECT_TRUE(moves_with_the_cue(nnc::Motion::kRzPlus, wrench_of(2, 0, 3)))
      << "rotations: no check";
}

}  // namespace
}  // namespace rac::cell
