#include "rt/cell/insertion/exploration.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "rt/cell/insertion/contact_cues.hpp"

namespace rac::cell {

Explorer::Explorer(const ExplorationConfig& config, const nnc::MotionIncrements& increments)
    : config_(config), increments_(increments) {}

void Explorer::reset() {
  x_ = y_ = theta_ = 0;
  searching_ = exhausted_ = false;
}

std::optional<nnc::Motion> Explorer::next(const Wrench& steady, bool free_space) {
  if (!config_.enabled || exhausted_) return std::nullopt;
  if (free_space || has_lateral_cue(steady, config_.cue_lateral_lb, config_.cue_ratio))
    return std::nullopt;  // descend, or the NNC's turn
  searching_ = true;
  // Hold the contact force in a band: too light and the tip lifts off the face (a lateral
  // step would then be made in free space), too hard and friction grows.
  const double fz = steady[2];
  if (fz > 2.5 * config_.contact_force_lb) return nnc::Motion::kZPlus;
  if (fz < 0.3 * config_.contact_force_lb) return nnc::Motion::kZMinus;
  // Advance along the spiral r = pitch · theta / 2pi by about one step of arc length.
  const double r = config_.pitch_mm * theta_ / (2 * std::numbers::pi);
  theta_ += config_.step_mm / std::max(r, config_.step_mm);
  const double rr = config_.pitch_mm * theta_ / (2 * std::numbers::pi);
  if (rr > config_.max_radius_mm) {
    exhausted_ = true;
    return std::nullopt;
  }
  const double tx = rr * std::cos(theta_);
  const double ty = rr * std::sin(theta_);
  // The primitive lateral motion that brings the commanded tip closest to the target.
  const double s = increments_.linear_mm;
  const struct {
    nnc::Motion m;
    double dx, dy;
  } options[] = {{nnc::Motion::kXPlus, s, 0},
                 {nnc::Motion::kXMinus, -s, 0},
                 {nnc::Motion::kYPlus, 0, s},
                 {nnc::Motion::kYMinus, 0, -s}};
  auto best = options[0];
  double best_d = 1e9;
  for (const auto& o : options) {
    const double d = std::hypot(x_ + o.dx - tx, y_ + o.dy - ty);
    if (d < best_d) {
      best_d = d;
      best = o;
    }
  }
  x_ += best.dx;
  y_ += best.dy;
  return best.m;
}

}  // namespace rac::cell
