#include "rt/cell/insertion/insertion_procedure.hpp"

namespace rac::cell {

InsertionReport run_insertion(InsertionContext& ctx, const InsertionPlan& plan, int index) {
  InsertionStep insertion(ctx, plan, index);
  std::optional<SteadyReading> reading = insertion.start();
  while (reading) reading = insertion.step(*reading).next;
  return insertion.finish();
}

}  // namespace rac::cell
