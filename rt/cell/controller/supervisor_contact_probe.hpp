#pragma once
// The simulated cell's contact state for the traces: cellsim answers the supervisor command
// TRUTH with "... state=two_point ..." (io/sim/simulated_cell.cpp). On the lock-step clock the
// exchange takes no simulated time, so asking after every step changes nothing the controller
// sees; on real hardware there is no truth to ask (no probe: the column stays empty).
#include <functional>
#include <string>

#include "io/val/supervisor_terminal.hpp"
#include "rt/cell/insertion/cell_ports.hpp"

namespace rac::cell {

class SupervisorContactProbe final : public ContactProbe {
 public:
  using Ask = std::function<val::SupervisorReply(const std::string&)>;
  explicit SupervisorContactProbe(Ask ask) : ask_(std::move(ask)) {}
  /// The state word of TRUTH's reply; "unknown" when cellsim refused or did not name one.
  std::string contact_state() override;

 private:
  Ask ask_;
};

/// The value of `state=` in a TRUTH reply line, or "" when there is none.
[[nodiscard]] std::string truth_state(const std::string& line);

}  // namespace rac::cell
