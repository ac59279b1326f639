// The insertion step on its own (issue #15): the real NNC (the derived PKB), the real safety
// and the step's own rules, driven through fake ports — an arm that adds each increment to its
// pose, and a sensor that reads a scripted world at that pose. One test per stop condition,
// then the learning states, the learning guards and the choice guards.
#include <gtest/gtest.h>

#include <functional>
#include <set>

#include "nnc/derived_pkb.hpp"
#include "nnc/wrench.hpp"
#include "rt/cell/insertion/insertion_procedure.hpp"
#include "rt/cell/insertion/insertion_step.hpp"

namespace rac::cell {
namespace {

using nnc::wrench_of;

using nnc::Motion;

// VAL's side: the pose moves by each increment. Move number `fail_at` (1-based) fails, after
// `on_fail` ran (the real port trips the cause that refused it: envelope, link, ...).
class FakeArm final : public MotionPort {
 public:
  std::optional<Pose> move(const Pose& increment) override {
    ++moves;
    if (moves == fail_at) {
      if (on_fail) on_fail();
      return std::nullopt;
    }
    now += increment;
    return now;
  }
  Pose pose() override { return now; }

  Pose now = Pose::Zero();  // the start: 8 mm (start_height_mm) above the top face
  int moves = 0;
  int fail_at = 0;
  std::function<void()> on_fail;
};

// The world's steady wrench at the arm's pose. Reading number `fail_at` (1-based; the first
// is the one before the first step) fails after `on_fail` ran; `tare_fails` fails the tare.
class FakeSensor final : public SensorPort {
 public:
  using World = std::function<Wrench(const Pose&)>;
  FakeSensor(const FakeArm& arm, World world) : arm_(arm), world(std::move(world)) {}

  std::optional<Wrench> bias() override {
    if (tare_fails) return std::nullopt;
    return bias_moved;
  }
  std::optional<SteadyReading> read_steady() override {
    ++reads;
    if (reads == fail_at) {
      if (on_fail) on_fail();
      return std::nullopt;
    }
    SteadyReading r;
    r.wrench = world(arm_.now);
    return r;
  }

 private:
  const FakeArm& arm_;

 public:
  World world;
  bool tare_fails = false;
  Wrench bias_moved = Wrench::Zero();
  int reads = 0;
  int fail_at = 0;
  std::function<void()> on_fail;
};

Wrench free_space(const Pose&) { return Wrench::Zero(); }

// A push from the -X side until the tip has moved 0.2 mm along X+, free space after: the
// PKB's X+ relieves it completely (a pair the selection learns), then the way down is free.
Wrench push_until_x_plus(const Pose& p) { return p[0] < 0.2 ? wrench_of(6, 0, 0) : Wrench::Zero(); }

// Free space down to 0.2 mm below the top face, then a stiff face (100 lb/mm): the first
// step that reaches it reads 20 lb, beyond the selection's F_limit of 15.
Wrench stiff_face(const Pose& p) {
  const double below_face = -8.2 - p[2];
  return below_face > 0 ? wrench_of(0, 0, 100 * below_face) : Wrench::Zero();
}

nnc::LearningProfile small_profile() {
  nnc::LearningProfile p;
  p.kb_capacity = 64;
  return p;
}

// The cell as one insertion sees it.
struct Cell {
  explicit Cell(FakeSensor::World world,
                nnc::KnowledgeBase kb = nnc::derived_pkb(nnc::PkbKind::kChamfered))
      : nnc(small_profile(), nnc::FtScaling{}, kb), sensor(arm, std::move(world)) {}

  InsertionReport run(nnc::LearningState learning = nnc::LearningState::kOn) {
    InsertionPlan plan;
    plan.parts = "circular-chamfered";
    plan.offset = {-0.8, -0.4, 0};
    plan.learning = learning;
    return run_insertion(ctx, plan, 1);
  }

  nnc::NncController nnc;
  FakeArm arm;
  FakeSensor sensor;
  Safety safety;
  InsertionContext ctx{InsertionSettings{}, nnc, {sensor, arm}, safety, rt::real_clock()};
};

std::vector<std::string> motions(const InsertionReport& r) {
  std::vector<std::string> out;
  for (const auto& s : r.steps) out.push_back(s.motion);
  return out;
}

// --- stop conditions -------------------------------------------------------------------------

TEST(InsertionStep, FreeSpaceDescendsToTheEndDepthAndReportsOk) {
  Cell cell(free_space);
  cell.ctx.settings.increments.linear_mm = 0.5;  // exact in binary: the depth adds up exactly
  const InsertionReport r = cell.run();
  EXPECT_EQ(r.result, "ok") << r.comment;
  // 8 mm above the face to 12 mm below it at 0.5 mm a step.
  EXPECT_EQ(r.total_motions, 40);
  EXPECT_EQ(r.alignment_motions, 0);
  EXPECT_EQ(r.depth_mm, 12.0);
  const std::vector<std::string> made = motions(r);
  EXPECT_EQ(std::set<std::string>(made.begin(), made.end()), std::set<std::string>{"Z-"});
  EXPECT_EQ(r.learning, "ON");
  EXPECT_EQ(r.parts, "circular-chamfered");
  EXPECT_EQ(r.kb_size, 12);
  EXPECT_TRUE(cell.safety.motion_allowed());
}

TEST(InsertionStep, OneStepReadsOneReadingAndDecidesOnce) {
  Cell cell(free_space);
  InsertionPlan plan;
  InsertionStep insertion(cell.ctx, plan, 1);
  const auto first = insertion.start();
  ASSERT_TRUE(first);
  const StepDecision d = insertion.step(*first);
  EXPECT_FALSE(d.stop);
  ASSERT_TRUE(d.next);
  EXPECT_EQ(d.motion, Motion::kZMinus);
  EXPECT_EQ(d.source, MotionSource::kNnc);
  EXPECT_EQ(cell.arm.moves, 1);
  EXPECT_EQ(cell.sensor.reads, 2);
  EXPECT_EQ(insertion.steps(), 1);
  EXPECT_EQ(insertion.report().steps.size(), 1u);
  EXPECT_EQ(insertion.report().result, "stopped");  // not finished yet
}

TEST(InsertionStep, ASafeStateStopsBeforeTheNextMoveWithItsCauseAsResult) {
  const std::pair<SafetyCause, std::string> cases[] = {
      {SafetyCause::kForceLimit, "force_limit"},
      {SafetyCause::kSensorFault, "sensor_fault"},
      {SafetyCause::kAlterAbort, "alter_abort"},
      {SafetyCause::kLinkLost, "alter_abort"},
      {SafetyCause::kAlterNearMisses, "alter_near_misses"},
      {SafetyCause::kMotionEnvelope, "motion_envelope"},
      {SafetyCause::kValEStop, "val_estop"},
      {SafetyCause::kOperatorStop, "stopped"},
      {SafetyCause::kKnowledgeBaseError, "stopped"},
  };
  for (const auto& [cause, result] : cases) {
    SCOPED_TRACE(std::string(to_string(cause)));
    Cell cell(free_space);
    cell.ctx.hooks.before_step = [&cell, cause = cause](int insertion, int step) {
      EXPECT_EQ(insertion, 1);
      if (step == 3) cell.safety.trip(cause, cell.ctx.clock.now());
    };
    const InsertionReport r = cell.run();
    EXPECT_EQ(r.result, result);
    EXPECT_EQ(r.comment, "safety: " + std::string(to_string(cause)));
    EXPECT_EQ(r.total_motions, 2);  // steps 1 and 2 moved; step 3 did not
    EXPECT_EQ(cell.arm.moves, 2);
  }
}

TEST(InsertionStep, TheStepLimitEndsInATimeout) {
  Cell cell(free_space);
  cell.ctx.settings.insertion.max_steps = 5;
  int before_step_calls = 0;
  cell.ctx.hooks.before_step = [&](int, int) { ++before_step_calls; };
  const InsertionReport r = cell.run();
  EXPECT_EQ(r.result, "timeout");
  EXPECT_EQ(r.comment, "step limit reached");
  EXPECT_EQ(r.total_motions, 5);
  EXPECT_EQ(before_step_calls, 6);  // the sixth step is the one that stops
}

TEST(InsertionStep, BackAndForthWithoutProgressIsAnOscillation) {
  // A push from whichever side the tip is not on: the PKB answers X- then X+ for ever.
  Cell cell([](const Pose& p) { return p[0] < -0.1 ? wrench_of(6, 0, 0) : wrench_of(-6, 0, 0); });
  const InsertionReport r = cell.run();
  EXPECT_EQ(r.result, "oscillation") << r.comment;
  EXPECT_EQ(r.comment, "back and forth without progress");
  EXPECT_GE(r.total_motions, cell.ctx.settings.insertion.oscillation_steps);
  EXPECT_LT(r.total_motions, cell.ctx.settings.insertion.max_steps);
  ASSERT_GE(r.steps.size(), 2u);
  EXPECT_EQ(r.steps[0].motion, "X-");
  EXPECT_EQ(r.steps[1].motion, "X+");
}

TEST(InsertionStep, NoMotionForAContactPatternStops) {
  // An empty knowledge base answers nothing; in contact nobody else has a motion.
  Cell cell([](const Pose&) { return wrench_of(0, 0, 5); }, nnc::KnowledgeBase(64));
  const InsertionReport r = cell.run();
  EXPECT_EQ(r.result, "stopped");
  EXPECT_EQ(r.comment, "the network gave no motion for a contact pattern");
  EXPECT_EQ(r.total_motions, 0);
  EXPECT_EQ(cell.arm.moves, 0);
}

TEST(InsertionStep, AFailedMoveStopsWithTheCauseThatRefusedIt) {
  Cell cell(free_space);
  cell.arm.fail_at = 3;
  cell.arm.on_fail = [&] { cell.safety.trip(SafetyCause::kMotionEnvelope, 0); };
  const InsertionReport r = cell.run();
  EXPECT_EQ(r.result, "motion_envelope");
  EXPECT_EQ(r.comment, "move failed: motion_envelope");
  EXPECT_EQ(r.total_motions, 2);  // the refused move is not counted
  EXPECT_EQ(r.steps.size(), 2u);
}

TEST(InsertionStep, NoSteadyReadingAfterAMoveStopsWithTheSensorFault) {
  Cell cell(free_space);
  cell.sensor.fail_at = 4;  // the first reading, then after moves 1 and 2; after move 3 fails
  cell.sensor.on_fail = [&] { cell.safety.trip(SafetyCause::kSensorFault, 0); };
  const InsertionReport r = cell.run();
  EXPECT_EQ(r.result, "sensor_fault");
  EXPECT_EQ(r.comment, "no steady reading after the move");
  EXPECT_EQ(r.total_motions, 3);  // the move was made
  EXPECT_EQ(r.steps.size(), 2u);  // but only two steps were read and judged
}

TEST(InsertionStep, AFailedTareOrFirstReadingNeverMoves) {
  Cell tare(free_space);
  tare.sensor.tare_fails = true;
  const InsertionReport t = tare.run();
  EXPECT_EQ(t.result, "sensor_fault");  // no cause tripped: the tare itself failed
  EXPECT_EQ(t.comment, "bias in free space failed");
  EXPECT_EQ(tare.arm.moves, 0);

  Cell first(free_space);
  first.sensor.fail_at = 1;
  first.sensor.on_fail = [&] { first.safety.trip(SafetyCause::kOperatorStop, 0); };
  const InsertionReport f = first.run();
  EXPECT_EQ(f.result, "stopped");
  EXPECT_EQ(first.arm.moves, 0);
}

TEST(InsertionStep, AFailedEkbSaveIsAKnowledgeBaseErrorThatStopsTheNextStep) {
  Cell cell(push_until_x_plus);
  int saves = 0;
  cell.ctx.hooks.save_ekb = [&](const nnc::KnowledgeBase& kb) {
    ++saves;
    EXPECT_EQ(kb.size(), 13u);  // the learnt pair is in the knowledge base it saves
    return false;
  };
  const InsertionReport r = cell.run();
  EXPECT_EQ(saves, 1);
  EXPECT_TRUE(cell.safety.active(SafetyCause::kKnowledgeBaseError));
  EXPECT_EQ(r.result, "stopped");
  EXPECT_EQ(r.comment, "safety: knowledge_base_error; learnt X+");
  EXPECT_EQ(r.total_motions, 1);
  EXPECT_EQ(r.new_patterns, 1);
}

TEST(InsertionStep, ALearntPairIsSavedAndTheInsertionGoesOn) {
  Cell cell(push_until_x_plus);
  cell.ctx.settings.increments.linear_mm = 0.5;
  int saves = 0;
  cell.ctx.hooks.save_ekb = [&](const nnc::KnowledgeBase&) { return ++saves > 0; };
  const InsertionReport r = cell.run();
  EXPECT_EQ(r.result, "ok") << r.comment;
  EXPECT_EQ(saves, 1);
  EXPECT_EQ(r.new_patterns, 1);
  EXPECT_EQ(r.learnt_motions, std::vector<std::string>{"X+"});
  EXPECT_EQ(r.comment, "learnt X+");
  EXPECT_EQ(r.alignment_motions, 1);
  EXPECT_EQ(r.total_motions, 41);  // X+, then 20 mm down at 0.5 mm a step
  EXPECT_EQ(r.kb_size, 13);
  EXPECT_EQ(r.steps[0].decision, "learn");
}

// The selection's error-recovery limit is its own safety cause (not the sampler's per-component
// force_limit), while the insertion's result keeps BRIEF's word, force_limit.
TEST(InsertionStep, ErrorRecoveryTripsItsOwnCauseAndStopsAsForceLimit) {
  Cell cell(stiff_face);
  const InsertionReport r = cell.run();
  EXPECT_EQ(r.result, "force_limit");
  EXPECT_EQ(r.comment, "F reached the limit: reposition");
  ASSERT_EQ(r.steps.size(), 21u);  // 20 steps down to the face, the 21st presses 0.2 mm in
  EXPECT_EQ(r.steps.back().decision, "error-recovery");
  EXPECT_NEAR(r.steps.back().f_after, 20, 1e-6);
  EXPECT_TRUE(cell.safety.active(SafetyCause::kErrorRecovery));
  EXPECT_FALSE(cell.safety.active(SafetyCause::kForceLimit));
  EXPECT_NEAR(cell.safety.snapshot()[static_cast<int>(SafetyCause::kErrorRecovery)].value, 20,
              1e-6);
  EXPECT_NEAR(r.max_force_lb, 20, 1e-6);
}

TEST(InsertionStep, AfterAStopStepDoesNothingMore) {
  Cell cell(free_space);
  cell.ctx.settings.insertion.max_steps = 0;
  InsertionStep insertion(cell.ctx, InsertionPlan{}, 1);
  const auto first = insertion.start();
  ASSERT_TRUE(first);
  EXPECT_EQ(insertion.step(*first).stop, InsertionResult::kTimeout);
  EXPECT_EQ(insertion.step(*first).stop, InsertionResult::kTimeout);
  EXPECT_EQ(insertion.steps(), 1);
  EXPECT_EQ(cell.arm.moves, 0);
}

// --- the report's words ----------------------------------------------------------------------

TEST(InsertionResult, NamesAreTheReportsWords) {
  const std::pair<InsertionResult, const char*> names[] = {
      {InsertionResult::kOk, "ok"},
      {InsertionResult::kForceLimit, "force_limit"},
      {InsertionResult::kOscillation, "oscillation"},
      {InsertionResult::kTimeout, "timeout"},
      {InsertionResult::kAlterAbort, "alter_abort"},
      {InsertionResult::kAlterNearMisses, "alter_near_misses"},
      {InsertionResult::kSensorFault, "sensor_fault"},
      {InsertionResult::kMotionEnvelope, "motion_envelope"},
      {InsertionResult::kValEStop, "val_estop"},
      {InsertionResult::kStopped, "stopped"},
  };
  for (const auto& [result, name] : names) EXPECT_EQ(to_string(result), name);
  EXPECT_EQ(to_string(MotionSource::kExplore), "explore");
  EXPECT_EQ(to_string(MotionSource::kDefault), "default");
}

TEST(InsertionResult, AnAbortOutranksANearMissStreak) {
  Safety s;
  s.trip(SafetyCause::kAlterNearMisses, 0);
  EXPECT_EQ(result_for(s), InsertionResult::kAlterNearMisses);
  s.trip(SafetyCause::kAlterAbort, 0);
  EXPECT_EQ(result_for(s), InsertionResult::kAlterAbort);
  s.trip(SafetyCause::kValEStop, 0);
  EXPECT_EQ(result_for(s), InsertionResult::kValEStop);
}

// --- learning states -------------------------------------------------------------------------

TEST(InsertionStep, ThePlansLearningStateReachesTheNetwork) {
  for (const auto state : {nnc::LearningState::kOn, nnc::LearningState::kOff,
                           nnc::LearningState::kStart, nnc::LearningState::kStop}) {
    SCOPED_TRACE(std::string(nnc::to_string(state)));
    Cell cell(push_until_x_plus);
    const InsertionReport r = cell.run(state);
    EXPECT_EQ(cell.nnc.state(), state);
    EXPECT_EQ(r.learning, nnc::to_string(state));
    EXPECT_EQ(r.new_patterns, nnc::learns(state) ? 1 : 0);
    EXPECT_EQ(r.result, "ok") << r.comment;
  }
}

// --- learning guards -------------------------------------------------------------------------

TEST(InsertionStep, AGuardsVetoTurnsALearnIntoARecallWithItsReason) {
  Cell cell(push_until_x_plus);
  cell.ctx.settings.guards.reject_contact_loss = true;  // the push vanished: contact lost
  const InsertionReport r = cell.run();
  EXPECT_EQ(r.new_patterns, 0);
  ASSERT_FALSE(r.steps.empty());
  EXPECT_EQ(r.steps[0].decision, "recall");
  EXPECT_EQ(r.steps[0].reason, "guard: contact lost, not relieved");
  EXPECT_EQ(r.result, "ok") << r.comment;
}

// --- choice guards ---------------------------------------------------------------------------

MotionSource first_source(Cell& cell, std::optional<Motion>* motion = nullptr) {
  InsertionStep insertion(cell.ctx, InsertionPlan{}, 1);
  const auto first = insertion.start();
  if (!first) {
    ADD_FAILURE() << "the insertion did not start: " << insertion.report().comment;
    return MotionSource::kDefault;
  }
  const StepDecision d = insertion.step(*first);
  if (motion != nullptr) *motion = d.motion;
  return d.source;
}

TEST(InsertionStep, TheFreeSpaceRuleDescendsWithoutAskingTheNetwork) {
  Cell asked(free_space);
  EXPECT_EQ(first_source(asked), MotionSource::kNnc);
  Cell rule(free_space);
  rule.ctx.settings.guards.free_space_rule = true;
  std::optional<Motion> motion;
  EXPECT_EQ(first_source(rule, &motion), MotionSource::kRule);
  EXPECT_EQ(motion, Motion::kZMinus);
  EXPECT_EQ(asked.nnc.stats().predict.count, 1u);
  EXPECT_EQ(rule.nnc.stats().predict.count, 0u);
}

TEST(InsertionStep, TheReflexAnswersWhenTheNetworkCannot) {
  const auto pressing = [](const Pose&) { return wrench_of(0, 0, 5); };
  Cell reflex(pressing, nnc::KnowledgeBase(64));
  reflex.ctx.settings.guards.reflex_when_unsure = true;
  std::optional<Motion> motion;
  EXPECT_EQ(first_source(reflex, &motion), MotionSource::kReflex);
  EXPECT_EQ(motion, Motion::kZPlus);  // relieves the dominant fz
}

TEST(InsertionStep, ALiftAgainstALateralPushBecomesTheMoveAwayFromIt) {
  const auto chamfer = [](const Pose&) { return wrench_of(3, 0, 9); };
  Cell plain(chamfer);
  std::optional<Motion> predicted;
  ASSERT_EQ(first_source(plain, &predicted), MotionSource::kNnc);
  ASSERT_EQ(predicted, Motion::kZPlus);  // the network lifts
  Cell guarded(chamfer);
  guarded.ctx.settings.guards.lateral_before_lift = true;
  std::optional<Motion> motion;
  EXPECT_EQ(first_source(guarded, &motion), MotionSource::kLateral);
  EXPECT_EQ(motion, Motion::kXPlus);
}

TEST(InsertionStep, TheObserverSeesEveryJudgedStep) {
  Cell cell(push_until_x_plus);
  std::vector<MotionSource> sources;
  int learnt = 0;
  cell.ctx.hooks.after_step = [&](const StepView& v) {
    sources.push_back(v.source);
    learnt += v.learnt ? 1 : 0;
    EXPECT_EQ(v.trace.step, static_cast<int>(sources.size()));
  };
  rt::LatencyHistogram predict_time;
  cell.ctx.hooks.predict_time = &predict_time;
  const InsertionReport r = cell.run();
  EXPECT_EQ(sources.size(), r.steps.size());
  EXPECT_EQ(learnt, 1);
  EXPECT_EQ(predict_time.summary().count, r.steps.size());
}

TEST(InsertionStep, ABiasThatMovedSinceTheLastTareIsReported) {
  Cell cell(free_space);
  bool tared_before = false;
  cell.ctx.hooks.tared_before = &tared_before;
  cell.sensor.bias_moved = wrench_of(0.4, 0, 0);
  EXPECT_EQ(cell.run().comment, "");  // the first tare has nothing to compare with
  EXPECT_TRUE(tared_before);
  cell.arm.now = Pose::Zero();
  EXPECT_EQ(cell.run().comment, "bias moved 0.40 lb since the last insertion");
}

}  // namespace
}  // namespace rac::cell
