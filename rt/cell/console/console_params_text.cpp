#include "rt/cell/console/console_params_text.hpp"

namespace rac::cell {

std::string get_param(const CellController& cell, const std::string& name) {
  const InsertionConfig p = cell.insertion_params();
  if (name == "max_steps") return std::to_string(p.max_steps);
  if (name == "end_depth_mm") return std::to_string(p.end_depth_mm);
  return "unknown";
}

std::string set_param(CellController& cell, const std::string& name, double value) {
  if (name == "max_steps") {
    if (value < 1 || value > 100000 || value != static_cast<int>(value))
      return "max_steps must be a whole number 1..100000";
    cell.update_insertion_params(
        [&](InsertionConfig& p) { p.max_steps = static_cast<int>(value); });
    return "";
  }
  if (name == "end_depth_mm") {
    if (value < 0.5 || value > 20) return "end_depth_mm must be 0.5..20";
    cell.update_insertion_params([&](InsertionConfig& p) { p.end_depth_mm = value; });
    return "";
  }
  return "unknown parameter " + name;
}

}  // namespace rac::cell
