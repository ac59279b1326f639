#pragma once
// Validation of network inputs without throwing, so the per-step calls can report a bad input
// as a status (real-time safe) and the non-real-time callers can turn it into an InputError.
#include <Eigen/Core>
#include <cstdint>
#include <string>

namespace rac::nnc {

enum class InputFault : std::uint8_t {
  kNone = 0,
  kWrongDimension = 1,  ///< index holds the dimension received, value the one expected
  kNotFinite = 2,       ///< NaN or inf at index
  kBelowZero = 3,       ///< value < 0 at index
  kAboveOne = 4,        ///< value > 1 at index
  kNotBinary = 5,       ///< ART-1: value neither 0 nor 1 at index
  kEmpty = 6,           ///< ART-1: no bit set (|I| = 0, vigilance undefined)
};

struct InputCheck {
  InputFault fault = InputFault::kNone;
  Eigen::Index index = 0;
  double value = 0.0;
  [[nodiscard]] bool ok() const noexcept { return fault == InputFault::kNone; }
};

/// Fuzzy ART input: `expected` values, each finite and in [0, 1]. Real-time safe.
InputCheck check_unit_interval(const Eigen::Ref<const Eigen::VectorXd>& x,
                               Eigen::Index expected) noexcept;

/// ART-1 input: `expected` values, each exactly 0 or 1, at least one 1. Real-time safe.
InputCheck check_binary(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Index expected) noexcept;

/// "input element 3 is 1.2, above 1" and the like (allocates; not for real-time use).
std::string describe(const InputCheck& check);

/// Throws InputError with describe(check), prefixed by `what`, unless check.ok().
void throw_if_bad(const InputCheck& check, const char* what);

}  // namespace rac::nnc
