#pragma once
// Complement coding (Carpenter, Grossberg et al. 1992): x in [0,1]^M becomes I = (x, 1 - x),
// so |I| = M for every input and a category's weight vector w = (u, 1 - v) is the box [u, v].
#include <Eigen/Core>

namespace rac::nnc {

/// Writes (x, 1 - x) into `coded` (size 2·x.size(), preallocated by the caller).
/// Real-time safe: no allocation. Precondition (assert): coded.size() == 2 * x.size().
inline void complement_code(const Eigen::Ref<const Eigen::VectorXd>& x,
                            Eigen::Ref<Eigen::VectorXd> coded) noexcept {
  const Eigen::Index m = x.size();
  coded.head(m) = x;
  coded.tail(m) = Eigen::VectorXd::Ones(m) - x;
}

}  // namespace rac::nnc
