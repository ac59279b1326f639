#include "nnc/input_check.hpp"

#include <cmath>
#include <sstream>

#include "nnc/errors.hpp"

namespace rac::nnc {

InputCheck check_unit_interval(const Eigen::Ref<const Eigen::VectorXd>& x,
                               Eigen::Index expected) noexcept {
  if (x.size() != expected) {
    return {InputFault::kWrongDimension, x.size(), static_cast<double>(expected)};
  }
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double v = x[i];
    if (!std::isfinite(v)) return {InputFault::kNotFinite, i, v};
    if (v < 0.0) return {InputFault::kBelowZero, i, v};
    if (v > 1.0) return {InputFault::kAboveOne, i, v};
  }
  return {};
}

InputCheck check_binary(const Eigen::Ref<const Eigen::VectorXd>& x,
                        Eigen::Index expected) noexcept {
  if (x.size() != expected) {
    return {InputFault::kWrongDimension, x.size(), static_cast<double>(expected)};
  }
  bool any = false;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    const double v = x[i];
    if (v != 0.0 && v != 1.0) return {InputFault::kNotBinary, i, v};
    any = any || v == 1.0;
  }
  if (!any) return {InputFault::kEmpty, 0, 0.0};
  return {};
}

std::string describe(const InputCheck& check) {
  std::ostringstream out;
  out.precision(17);
  const Eigen::Index element = check.index + 1;  // 1-based for people
  switch (check.fault) {
    case InputFault::kNone:
      out << "input is valid";
      break;
    case InputFault::kWrongDimension:
      out << "input has " << check.index << " values, expected " << check.value;
      break;
    case InputFault::kNotFinite:
      out << "input value " << element << " is not a finite number (" << check.value << ")";
      break;
    case InputFault::kBelowZero:
      out << "input value " << element << " is " << check.value << ", below 0";
      break;
    case InputFault::kAboveOne:
      out << "input value " << element << " is " << check.value << ", above 1";
      break;
    case InputFault::kNotBinary:
      out << "input value " << element << " is " << check.value << ", not 0 or 1";
      break;
    case InputFault::kEmpty:
      out << "input has no bit set (ART-1 needs at least one 1)";
      break;
  }
  return out.str();
}

void throw_if_bad(const InputCheck& check, const char* what) {
  if (!check.ok()) throw InputError(std::string(what) + ": " + describe(check));
}

}  // namespace rac::nnc
