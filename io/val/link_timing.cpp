#include "io/val/link_timing.hpp"

#include <cstdio>

namespace rac::val {

rt::Nanos LinkTiming::byte_time() const noexcept {
  return baud > 0 ? kBitsPerByte * rt::kNanosPerSecond / baud : 0;
}

rt::Nanos LinkTiming::wire_time(std::size_t bytes) const noexcept {
  return baud > 0 ? static_cast<rt::Nanos>(bytes) * kBitsPerByte * rt::kNanosPerSecond / baud : 0;
}

rt::Nanos LinkTiming::host_budget(std::size_t request_bytes,
                                  std::size_t reply_bytes) const noexcept {
  return period - wire_time(request_bytes) - wire_time(reply_bytes);
}

rt::Nanos LinkTiming::nominal_host_budget() const noexcept {
  return host_budget(kNominalRequestFrame, kNominalReplyFrame);
}

std::string LinkTiming::describe() const {
  char buf[200];
  std::snprintf(buf, sizeof buf,
                "ALTER link: period %.3f ms, %d baud, request %zu B = %.3f ms, reply %zu B = "
                "%.3f ms, host budget %.3f ms",
                rt::to_millis(period), baud, kNominalRequestFrame,
                rt::to_millis(wire_time(kNominalRequestFrame)), kNominalReplyFrame,
                rt::to_millis(wire_time(kNominalReplyFrame)), rt::to_millis(nominal_host_budget()));
  return buf;
}

}  // namespace rac::val
