#include "rt/cell/insertion/insertion_report.hpp"

namespace rac::cell {

InsertionReport report_for(const InsertionPlan& plan, int index) {
  InsertionReport r;
  r.index = index;
  r.parts = plan.parts;
  r.offset = plan.offset;
  r.learning = std::string(nnc::to_string(plan.learning));
  r.envelope = plan.envelope;
  return r;
}

}  // namespace rac::cell
