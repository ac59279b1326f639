#pragma once
// The project's timing model of one ALTER cycle (BRIEF.md, "VAL II links"):
//
//   t0                 VAL starts sending its request
//   t0 + W(request)    the request's last byte has arrived at the host
//   ... host turnaround: last request byte read -> last reply byte written ...
//   t0 + period        the reply must be complete at VAL
//
// W(n) = n bytes x 10 bits (8N1) / baud. Host budget = period - W(request) - W(reply).
// A turnaround above near_miss_fraction x budget is a near-miss; above the budget, late.
// Both sides compute the budget at link start from the nominal framed sizes (request 25
// bytes, reply 21 bytes, no DLE doubling) and print it; per cycle they use the actual sizes.
#include <cstddef>
#include <string>

#include "rt/core/clock.hpp"

namespace rac::val {

constexpr int kBitsPerByte = 10;  // start bit, 8 data bits, stop bit
constexpr int kDefaultAlterBaud = 38400;
constexpr int kDefaultSupervisorBaud = 9600;
constexpr rt::Nanos kDefaultPeriod = 28 * rt::kNanosPerMilli;
constexpr std::size_t kNominalRequestFrame = 25;
constexpr std::size_t kNominalReplyFrame = 21;

struct LinkTiming {
  rt::Nanos period = kDefaultPeriod;  // [ns]
  int baud = kDefaultAlterBaud;       // [bit/s]; 0 = no wire time (stress runs)

  /// Time one byte takes on the line [ns] (0 when baud is 0).
  [[nodiscard]] rt::Nanos byte_time() const noexcept;
  /// Time `bytes` bytes take on the line [ns].
  [[nodiscard]] rt::Nanos wire_time(std::size_t bytes) const noexcept;
  /// period - W(request) - W(reply) [ns]; may be <= 0 for an impossible configuration.
  [[nodiscard]] rt::Nanos host_budget(std::size_t request_bytes,
                                      std::size_t reply_bytes) const noexcept;
  /// The budget for the nominal message sizes [ns].
  [[nodiscard]] rt::Nanos nominal_host_budget() const noexcept;
  /// "ALTER link: period 28.000 ms, 38400 baud, request 25 B = 6.510 ms, reply 21 B =
  /// 5.469 ms, host budget 16.021 ms". Not RT (allocates).
  [[nodiscard]] std::string describe() const;
};

}  // namespace rac::val
