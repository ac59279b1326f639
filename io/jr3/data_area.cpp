#include "io/jr3/data_area.hpp"

#include <algorithm>
#include <cmath>

namespace rac::jr3 {

std::int16_t units_to_counts(double value, double full_scale) noexcept {
  if (!(full_scale > 0) || !std::isfinite(value)) return 0;
  const double counts = std::round(value * kCountsPerFullScale / full_scale);
  return static_cast<std::int16_t>(std::clamp(counts, -32768.0, 32767.0));
}

}  // namespace rac::jr3
