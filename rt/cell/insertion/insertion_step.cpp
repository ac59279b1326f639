#include "rt/cell/insertion/insertion_step.hpp"

#include <algorithm>
#include <cstdio>

#include "rt/cell/insertion/learning_guards.hpp"

namespace rac::cell {
namespace {

std::array<double, 6> to_array(const Eigen::Matrix<double, 6, 1>& v) {
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

}  // namespace

InsertionSettings insertion_settings(const InsertionConfig& insertion, const SensorConfig& sensor,
                                     const CellProfile& profile) {
  return {insertion, profile.guards, profile.exploration, profile.increments,
          sensor.bias_drift_warn_lb};
}

InsertionStep::InsertionStep(InsertionContext& ctx, const InsertionPlan& plan, int index)
    : ctx_(ctx),
      settings_(ctx.settings),
      plan_(plan),
      index_(index),
      report_(report_for(plan, index)),
      chooser_(settings_.guards, settings_.exploration, settings_.increments),
      oscillation_(static_cast<std::size_t>(settings_.insertion.oscillation_steps)) {}

std::optional<SteadyReading> InsertionStep::start() {
  t_start_ = ctx_.clock.now();
  ctx_.nnc.begin_insertion(static_cast<std::uint32_t>(index_), plan_.learning);
  processing_before_ = ctx_.nnc.stats().processing_ns;
  const auto bias = ctx_.ports.sensor.bias();
  if (!bias) {
    const InsertionResult cause = result_for(ctx_.safety);
    stop(cause == InsertionResult::kStopped ? InsertionResult::kSensorFault : cause,
         "bias in free space failed");
    return std::nullopt;
  }
  note_bias(*bias);
  start_ = pose_ = ctx_.ports.motion.pose();
  auto first = ctx_.ports.sensor.read_steady();
  if (!first) {
    stop(result_for(ctx_.safety));
    return std::nullopt;
  }
  note_force(*first);
  started_ = true;
  return first;
}

StepDecision InsertionStep::step(const SteadyReading& before) {
  if (result_ || !started_) return {.stop = result_.value_or(InsertionResult::kStopped)};
  ++step_;
  if (ctx_.hooks.before_step) ctx_.hooks.before_step(index_, step_);
  if (const auto end = check_limits()) return {.stop = end};
  const bool free_space = before.wrench.norm() < settings_.insertion.free_space_lb;
  return move_and_read(before, free_space);
}

// The stop conditions checked before a step moves: the depth reached, a safe state, the limit.
std::optional<InsertionResult> InsertionStep::check_limits() {
  report_.depth_mm = depth_mm();
  if (report_.depth_mm >= settings_.insertion.end_depth_mm) return stop(InsertionResult::kOk);
  if (!ctx_.safety.motion_allowed()) {
    return stop(result_for(ctx_.safety), "safety: " + ctx_.safety.describe_active());
  }
  if (step_ > settings_.insertion.max_steps) {
    return stop(InsertionResult::kTimeout, "step limit reached");
  }
  return std::nullopt;
}

StepDecision InsertionStep::move_and_read(const SteadyReading& before, bool free_space) {
  const MotionChoice choice = chooser_.choose(ctx_.nnc, before.wrench, free_space);
  if (choice.predicted && ctx_.hooks.predict_time != nullptr) {
    ctx_.hooks.predict_time->record(ctx_.nnc.stats().predict.last_ns);
  }
  StepDecision d{.source = choice.source};
  if (!choice.motion) {
    d.stop = stop(InsertionResult::kStopped, "the network gave no motion for a contact pattern");
    return d;
  }
  const auto pose = ctx_.ports.motion.move(nnc::increment_of(*choice.motion, settings_.increments));
  if (!pose) {
    d.stop = stop(result_for(ctx_.safety), "move failed: " + ctx_.safety.describe_active());
    return d;
  }
  d.motion = choice.motion;
  chooser_.record(*choice.motion, before.wrench);
  const Pose pose_before = pose_;
  pose_ = *pose;
  count_motion(choice);
  const auto after = ctx_.ports.sensor.read_steady();
  if (!after) {
    d.stop = stop(result_for(ctx_.safety), "no steady reading after the move");
    return d;
  }
  note_force(*after);
  const nnc::StepOutcome outcome = observe(before, choice, *after, pose_before, free_space);
  d.learnt = outcome.learnt;
  if (outcome.selection.decision == nnc::Decision::kErrorRecovery) {
    // BRIEF: F >= F_limit: stop, alert, reposition.
    ctx_.safety.trip(SafetyCause::kErrorRecovery, ctx_.clock.now(), outcome.selection.f_after);
    d.stop = stop(InsertionResult::kForceLimit, "F reached the limit: reposition");
    return d;
  }
  report_.depth_mm = depth_mm();
  if (oscillation_.record(*choice.motion, report_.depth_mm)) {
    d.stop = stop(InsertionResult::kOscillation, "back and forth without progress");
    return d;
  }
  d.next = *after;
  return d;
}

// The learning guards and the pattern-motion selection on the step just made; the trace and
// the observer hear of it.
nnc::StepOutcome InsertionStep::observe(const SteadyReading& before, const MotionChoice& choice,
                                        const SteadyReading& after, const Pose& pose_before,
                                        bool free_space) {
  const nnc::Motion motion = *choice.motion;
  StepTrace trace = trace_of(before, motion, after);
  const GuardVerdict verdict =
      check_guards(settings_.guards, settings_.insertion, before, motion, after, pose_before, pose_,
                   ctx_.nnc.knowledge_base(), previous_lateral_);
  if (nnc::is_linear(motion) && !nnc::is_along_insertion_axis(motion)) previous_lateral_ = motion;
  // A guard's veto (or an exploration step, which never teaches) turns the step into a
  // recall: observe() then sees it as not creditable, which its rules never learn from.
  const bool exploring = choice.source == MotionSource::kExplore;
  const bool creditable = verdict.allows && !exploring;
  const auto outcome =
      ctx_.nnc.observe(before.wrench, motion, after.wrench, free_space || !creditable);
  trace.f_before = outcome.selection.f_before;
  trace.f_after = outcome.selection.f_after;
  trace.decision = exploring ? "explore" : std::string(nnc::to_string(outcome.selection.decision));
  trace.reason = verdict.allows || outcome.selection.decision != nnc::Decision::kRecall
                     ? std::string(nnc::to_string(outcome.selection.reason))
                     : verdict.reason;
  if (outcome.learnt) learnt(trace.motion);
  report_.steps.push_back(std::move(trace));
  if (ctx_.hooks.after_step) {
    ctx_.hooks.after_step({index_, report_.steps.back(), choice.source, depth_mm(), outcome.learnt,
                           ctx_.nnc.knowledge_base()});
  }
  return outcome;
}

StepTrace InsertionStep::trace_of(const SteadyReading& before, nnc::Motion motion,
                                  const SteadyReading& after) const {
  StepTrace trace;
  trace.step = step_;
  trace.time_s = rt::to_seconds(ctx_.clock.now() - t_start_);
  trace.motion = std::string(nnc::to_string(motion));
  trace.before = to_array(before.wrench);
  trace.after = to_array(after.wrench);
  trace.pose = to_array(pose_);
  if (ctx_.ports.contact != nullptr) trace.contact_state = ctx_.ports.contact->contact_state();
  return trace;
}

// A pair joined the EKB: timed, counted, and saved before the next motion. A failed save is a
// knowledge base error: the safe state, and the next step stops.
void InsertionStep::learnt(const std::string& motion) {
  if (ctx_.hooks.retrain_time != nullptr) {
    ctx_.hooks.retrain_time->record(ctx_.nnc.stats().retrain.last_ns);
  }
  report_.learnt_motions.push_back(motion);
  ++report_.new_patterns;
  if (ctx_.hooks.save_ekb && !ctx_.hooks.save_ekb(ctx_.nnc.knowledge_base())) {
    ctx_.safety.trip(SafetyCause::kKnowledgeBaseError, ctx_.clock.now());
  }
}

void InsertionStep::count_motion(const MotionChoice& choice) {
  ++report_.total_motions;
  if (choice.source == MotionSource::kExplore) {
    ++report_.exploration_motions;
  } else if (*choice.motion != nnc::kInsertionMotion) {
    ++report_.alignment_motions;
  }
}

void InsertionStep::note_bias(const Wrench& moved) {
  bool* tared_before = ctx_.hooks.tared_before;
  if (tared_before == nullptr) return;
  const double lb = moved.head<3>().cwiseAbs().maxCoeff();
  if (*tared_before && lb > settings_.bias_drift_warn_lb) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "bias moved %.2f lb since the last insertion", lb);
    report_.comment = buf;
  }
  *tared_before = true;
}

void InsertionStep::note_force(const SteadyReading& r) {
  const double f = r.wrench.norm();
  report_.max_force_lb = std::max({report_.max_force_lb, f, r.peak_during_move_lb});
  force_sum_ += f;
  ++readings_;
}

InsertionResult InsertionStep::stop(InsertionResult result, const std::string& why) {
  result_ = result;
  report_.result = std::string(to_string(result));
  if (!why.empty()) {
    if (!report_.comment.empty()) report_.comment += "; ";
    report_.comment += why;
  }
  return result;
}

// Depth of the tip below the hole's top face [mm], from VAL's pose: the insertion starts
// start_height_mm above the face, so the depth is the descent so far minus that height.
double InsertionStep::depth_mm() const {
  return (start_[2] - pose_[2]) - settings_.insertion.start_height_mm;
}

InsertionReport InsertionStep::finish() {
  if (!started_) return std::move(report_);
  report_.depth_mm = depth_mm();
  report_.mean_force_lb = readings_ > 0 ? force_sum_ / readings_ : 0;
  report_.processing_time_s = rt::to_seconds(ctx_.nnc.stats().processing_ns - processing_before_);
  report_.insertion_time_s = rt::to_seconds(ctx_.clock.now() - t_start_);
  report_.kb_size = static_cast<int>(ctx_.nnc.knowledge_base().size());
  if (!report_.learnt_motions.empty()) {
    std::string learnt = "learnt";
    for (const auto& m : report_.learnt_motions) learnt += " " + m;
    report_.comment = report_.comment.empty() ? learnt : report_.comment + "; " + learnt;
  }
  return std::move(report_);
}

}  // namespace rac::cell
