#include "rt/cell/insertion/oscillation_detector.hpp"

#include <algorithm>

namespace rac::cell {

OscillationDetector::OscillationDetector(std::size_t window, double progress_mm,
                                         std::size_t min_reversals)
    : window_(std::max<std::size_t>(window, 4)),
      progress_mm_(progress_mm),
      min_reversals_(min_reversals == 0 ? std::max<std::size_t>(window, 4) / 4 : min_reversals),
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
  for (std::size_t i = 1; i < window_; ++i) {
    const Step& prev = steps_[(next_ + i - 1) % window_];
    const Step& cur = steps_[(next_ + i) % window_];
    best = std::max(best, cur.depth_mm);
    reversals += cur.motion == nnc::opposite(prev.motion);
  }
  return best - start_depth < progress_mm_ && reversals >= min_reversals_;
}

}  // namespace rac::cell
