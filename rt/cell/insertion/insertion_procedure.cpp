#include "rt/cell/insertion/insertion_procedure.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "rt/cell/insertion/contact_cues.hpp"
#include "rt/cell/insertion/learning_guards.hpp"
#include "rt/cell/insertion/oscillation_detector.hpp"

namespace rac::cell {
namespace {

std::array<double, 6> to_array(const Eigen::Matrix<double, 6, 1>& v) {
  return {v[0], v[1], v[2], v[3], v[4], v[5]};
}

// Depth of the tip below the hole's top face [mm], from VAL's pose: the insertion starts
// start_height_mm above the face, so the depth is the descent so far minus that height.
double depth_of(const Pose& start, const Pose& now, double start_height_mm) {
  return (start[2] - now[2]) - start_height_mm;
}

// Everything the loop below keeps between steps.
struct Run {
  InsertionReport report;
  Pose start = Pose::Zero();
  Pose pose = Pose::Zero();
  SteadyReading before;
  double force_sum = 0;
  int readings = 0;
  std::uint64_t processing_start_ns = 0;

  void note_force(const SteadyReading& r) {
    const double f = r.wrench.norm();
    report.max_force_lb = std::max({report.max_force_lb, f, r.peak_during_move_lb});
    force_sum += f;
    ++readings;
  }
};

// The primitive reflex: the motion that relieves the dominant component (relative to the
// scaling's full scale), in the PKB's sign convention (fx > 0: the obstacle is on -X, move X+).
nnc::Motion reflex_motion(const Wrench& w, const nnc::FtScaling& scaling) {
  int axis = 0;
  double best = -1;
  for (int i = 0; i < 6; ++i) {
    const double v = std::fabs(w[i]) / scaling.full_scale[static_cast<std::size_t>(i)];
    if (v > best) {
      best = v;
      axis = i;
    }
  }
  return nnc::motion_for(axis, w[axis] >= 0 ? +1 : -1);
}

// Remembers a lift (Z+) made from a contact with a lateral cue, so that coming back down onto
// the same kind of contact is recognised as the start of a Z+/Z- cycle.
struct LiftMemory {
  static constexpr int kRecentSteps = 3;  // the lift, the descent back, and the new contact
  int steps_since_cue_lift = kRecentSteps + 1;

  [[nodiscard]] bool recent() const { return steps_since_cue_lift <= kRecentSteps; }
  void record(nnc::Motion motion, const Wrench& before) {
    ++steps_since_cue_lift;
    if (motion == nnc::Motion::kZPlus && (lateral_relief(before) || twist_relief(before))) {
      steps_since_cue_lift = 0;
    }
    if (!nnc::is_along_insertion_axis(motion)) {
      steps_since_cue_lift =
          kRecentSteps + 1;  // a lateral move or a twist was tried: the cycle is broken
    }
  }
};

// Chooses the step's motion: exploration first (when on), then the free-space rule (when on),
// then the network. `source` says which one decided, for the trace.
std::optional<nnc::Motion> choose_motion(ProcedureContext& ctx, Explorer& explorer,
                                         const SteadyReading& before, bool free_space,
                                         const LiftMemory& lifts, std::string& source) {
  if (auto m = explorer.next(before.wrench, free_space)) {
    source = "explore";
    return m;
  }
  if (free_space && ctx.profile.guards.free_space_rule) {
    source = "rule";
    return nnc::kInsertionMotion;
  }
  const auto prediction = ctx.nnc.predict(before.wrench);
  if (ctx.predict_time != nullptr) ctx.predict_time->record(ctx.nnc.stats().predict.last_ns);
  source = "nnc";
  const auto& guards = ctx.profile.guards;
  const bool lateral_now =
      guards.lateral_before_lift || (guards.lateral_after_lift && lifts.recent());
  if (prediction.motion && *prediction.motion == nnc::Motion::kZPlus && lateral_now) {
    if (auto twist = twist_relief(before.wrench);
        twist && guards.twist_after_lift && lifts.recent()) {
      source = "twist";
      return twist;
    }
    if (auto lateral = lateral_relief(before.wrench)) {
      source = "lateral";
      return lateral;
    }
  }
  if (prediction.motion && guards.act_with_the_cue &&
      !moves_with_the_cue(*prediction.motion, before.wrench)) {
    // A learnt lateral category recalled on the wrong side of the hole's axis: moving into
    // the push is never a relief. Move away from the larger push instead.
    if (auto relief = lateral_relief(before.wrench)) {
      source = "away";
      return relief;
    }
  }
  if (prediction.motion) return prediction.motion;
  if (!free_space && guards.reflex_when_unsure) {
    source = "reflex";
    return reflex_motion(before.wrench, ctx.nnc.knowledge_base().scaling());
  }
  if (free_space) {
    source = "default";  // nothing predicted in free space: keep descending
    return nnc::kInsertionMotion;
  }
  return std::nullopt;
}

bool finish(Run& run, const std::string& result, const std::string& why = "") {
  run.report.result = result;
  if (!why.empty()) {
    if (!run.report.comment.empty()) run.report.comment += "; ";
    run.report.comment += why;
  }
  return true;
}

}  // namespace

std::string result_for(const Safety& safety) {
  if (safety.active(SafetyCause::kValEStop)) return "val_estop";
  if (safety.active(SafetyCause::kMotionEnvelope)) return "motion_envelope";
  if (safety.active(SafetyCause::kForceLimit)) return "force_limit";
  if (safety.active(SafetyCause::kSensorFault)) return "sensor_fault";
  if (safety.active(SafetyCause::kAlterNearMisses) && !safety.active(SafetyCause::kAlterAbort)) {
    return "alter_near_misses";
  }
  if (safety.active(SafetyCause::kAlterAbort) || safety.active(SafetyCause::kLinkLost)) {
    return "alter_abort";
  }
  return "stopped";
}

InsertionReport run_insertion(ProcedureContext& ctx, const InsertionPlan& plan, int index) {
  Run run;
  run.report = report_for(plan, index);
  InsertionReport& rep = run.report;
  const rt::Nanos t_start = ctx.clock.now();
  ctx.nnc.begin_insertion(static_cast<std::uint32_t>(index), plan.learning);
  const rt::Nanos processing_before = ctx.nnc.stats().processing_ns;

  auto bias = ctx.sensor_port.bias();
  if (!bias) {
    finish(run, result_for(ctx.safety) == "stopped" ? "sensor_fault" : result_for(ctx.safety),
           "bias in free space failed");
    return rep;
  }
  if (ctx.biased_before != nullptr) {
    const double moved = bias->head<3>().cwiseAbs().maxCoeff();
    if (*ctx.biased_before && moved > ctx.sensor.bias_drift_warn_lb) {
      char buf[96];
      std::snprintf(buf, sizeof buf, "bias moved %.2f lb since the last insertion", moved);
      rep.comment = buf;
    }
    *ctx.biased_before = true;
  }
  run.start = run.pose = ctx.motion_port.pose();
  auto first = ctx.sensor_port.read_steady();
  if (!first) {
    finish(run, result_for(ctx.safety));
    return rep;
  }
  run.before = *first;
  run.note_force(run.before);

  Explorer explorer(ctx.profile.exploration, ctx.profile.increments);
  OscillationDetector oscillation(static_cast<std::size_t>(ctx.insertion.oscillation_steps));
  LiftMemory lifts;
  std::optional<nnc::Motion> previous_lateral;  // for the reversal guard
  bool done = false;
  for (int step = 1; !done; ++step) {
    if (ctx.before_step) ctx.before_step(index, step);
    rep.depth_mm = depth_of(run.start, run.pose, ctx.insertion.start_height_mm);
    if (rep.depth_mm >= ctx.insertion.end_depth_mm) {
      done = finish(run, "ok");
      break;
    }
    if (!ctx.safety.motion_allowed()) {
      done = finish(run, result_for(ctx.safety), "safety: " + ctx.safety.describe_active());
      break;
    }
    if (step > ctx.insertion.max_steps) {
      done = finish(run, "timeout", "step limit reached");
      break;
    }
    const bool free_space = run.before.wrench.norm() < ctx.insertion.free_space_lb;
    std::string source;
    const auto motion = choose_motion(ctx, explorer, run.before, free_space, lifts, source);
    if (!motion) {
      done = finish(run, "stopped", "the network gave no motion for a contact pattern");
      break;
    }
    const auto pose = ctx.motion_port.move(nnc::increment_of(*motion, ctx.profile.increments));
    if (!pose) {
      done = finish(run, result_for(ctx.safety), "move failed: " + ctx.safety.describe_active());
      break;
    }
    lifts.record(*motion, run.before.wrench);
    const Pose pose_before = run.pose;
    run.pose = *pose;
    ++rep.total_motions;
    if (source == "explore") {
      ++rep.exploration_motions;
    } else if (*motion != nnc::kInsertionMotion) {
      ++rep.alignment_motions;
    }
    const auto after = ctx.sensor_port.read_steady();
    if (!after) {
      done = finish(run, result_for(ctx.safety), "no steady reading after the move");
      break;
    }
    run.note_force(*after);

    StepTrace trace;
    trace.step = step;
    trace.time_s = rt::to_seconds(ctx.clock.now() - t_start);
    trace.motion = std::string(nnc::to_string(*motion));
    trace.before = to_array(run.before.wrench);
    trace.after = to_array(after->wrench);
    trace.pose = to_array(run.pose);
    if (ctx.contact != nullptr) trace.contact_state = ctx.contact->contact_state();

    const GuardVerdict verdict =
        check_guards(ctx.profile.guards, ctx.insertion, run.before, *motion, *after, pose_before,
                     run.pose, ctx.nnc.knowledge_base(), previous_lateral);
    if (nnc::is_linear(*motion) && !nnc::is_along_insertion_axis(*motion))
      previous_lateral = *motion;
    // A guard's veto (or an exploration step, which never teaches) turns the step into a
    // recall: observe() then sees it as not creditable, which its rules never learn from.
    const bool creditable = verdict.allows && source != "explore";
    const auto outcome =
        ctx.nnc.observe(run.before.wrench, *motion, after->wrench, free_space || !creditable);
    trace.f_before = outcome.selection.f_before;
    trace.f_after = outcome.selection.f_after;
    trace.decision =
        source == "explore" ? "explore" : std::string(nnc::to_string(outcome.selection.decision));
    trace.reason = verdict.allows || outcome.selection.decision != nnc::Decision::kRecall
                       ? std::string(nnc::to_string(outcome.selection.reason))
                       : verdict.reason;
    if (outcome.learnt) {
      if (ctx.retrain_time != nullptr) ctx.retrain_time->record(ctx.nnc.stats().retrain.last_ns);
      rep.learnt_motions.push_back(trace.motion);
      ++rep.new_patterns;
      if (ctx.save_ekb && !ctx.save_ekb(ctx.nnc.knowledge_base())) {
        ctx.safety.trip(SafetyCause::kKnowledgeBaseError, ctx.clock.now());
      }
    }
    rep.steps.push_back(trace);
    if (ctx.after_step) {
      ctx.after_step({index, trace, source,
                      depth_of(run.start, run.pose, ctx.insertion.start_height_mm), outcome.learnt,
                      ctx.nnc.knowledge_base()});
    }
    if (outcome.selection.decision == nnc::Decision::kErrorRecovery) {
      // BRIEF: F >= F_limit: stop, alert, reposition.
      ctx.safety.trip(SafetyCause::kForceLimit, ctx.clock.now(), outcome.selection.f_after);
      done = finish(run, "force_limit", "F reached the limit: reposition");
      break;
    }
    run.before = *after;
    rep.depth_mm = depth_of(run.start, run.pose, ctx.insertion.start_height_mm);
    if (oscillation.record(*motion, rep.depth_mm)) {
      done = finish(run, "oscillation", "back and forth without progress");
    }
  }
  rep.depth_mm = depth_of(run.start, run.pose, ctx.insertion.start_height_mm);
  rep.mean_force_lb = run.readings > 0 ? run.force_sum / run.readings : 0;
  rep.processing_time_s = rt::to_seconds(ctx.nnc.stats().processing_ns - processing_before);
  rep.insertion_time_s = rt::to_seconds(ctx.clock.now() - t_start);
  rep.kb_size = static_cast<int>(ctx.nnc.knowledge_base().size());
  if (!rep.learnt_motions.empty()) {
    std::string learnt = "learnt";
    for (const auto& m : rep.learnt_motions) learnt += " " + m;
    rep.comment = rep.comment.empty() ? learnt : rep.comment + "; " + learnt;
  }
  return rep;
}

}  // namespace rac::cell
