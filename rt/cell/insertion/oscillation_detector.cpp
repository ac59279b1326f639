#include "rt/cell/insertion/oscillation_detector.hpp"

#include <algorithm>
#include <array>
#include <cstdlib>

namespace rac::cell {

OscillationDetector::OscillationDetector(std::size_t window, double progress_mm,
                                         std::size_t min_reversals, std::size_t min_net)
    : window_(std::max<std::size_t>(window, 4)),
      progress_mm_(progress_mm),
      min_reversals_(min_reversals == 0 ? window_ / 4 : min_reversals),
      min_net_(min_net == 0 ? window_ / 4 : min_net),
      steps_(window_) {}

void OscillationDetector::reset() {
  next_ = 0;
  count_ = 0;
}

bool OscillationDetector::record(nnc::Motion motion, double depth_mm) {
  steps_[next_] = {motion, depth_mm};
  next_ = (next_ + 1) % window_;
  count_ = std::min(count_ + 1, window_);
  if (count_ < window_) return false;
  // Oldest first: steps_[next_] is the oldest once the ring is full.
  const double start_depth = steps_[next_].depth_mm;
  double best = start_depth;
  std::size_t reversals = 0;
  std::array<int, 6> net{};  // net steps per axis over the window
  net[static_cast<std::size_t>(nnc::axis_of(steps_[next_].motion))] +=
      nnc::sign_of(steps_[next_].motion);
  for (std::size_t i = 1; i < window_; ++i) {
    const Step& prev = steps_[(next_ + i - 1) % window_];
    const Step& cur = steps_[(next_ + i) % window_];
    best = std::max(best, cur.depth_mm);
    reversals += cur.motion == nnc::opposite(prev.motion);
    net[static_cast<std::size_t>(nnc::axis_of(cur.motion))] += nnc::sign_of(cur.motion);
  }
  std::size_t moved_on = 0;  // the largest net advance along X, Y or a rotation (not Z)
  for (std::size_t axis = 0; axis < net.size(); ++axis) {
    if (axis != 2) moved_on = std::max(moved_on, static_cast<std::size_t>(std::abs(net[axis])));
  }
  return best - start_depth < progress_mm_ && reversals >= min_reversals_ && moved_on < min_net_;
}

}  // namespace rac::cell
