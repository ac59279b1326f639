#pragma once
// Cuts a byte stream from one client into command lines (see line_protocol.hpp for the rules).
//
// Memory is bounded: the framer holds at most kMaxLineBytes + 1 bytes (the +1 is a possible
// '\r' before '\n'). A line that grows beyond that is not buffered: its bytes are dropped up to
// the next '\n', and then one FramedLine with too_long = true is delivered, so the server can
// answer it with one "ERR line-too-long" (one reply per line, as for any other line).
//
// Thread rules: one framer per connection, used by one thread at a time. Not real-time
// (the callback's line view points into the framer's own buffer, which it reuses).
#include <cstddef>
#include <functional>
#include <string>
#include <string_view>

#include "io/console/line_protocol.hpp"

namespace rac::console {

struct FramedLine {
  std::string_view text;   ///< the line without '\n' and without a trailing '\r'; empty if too_long
  bool too_long = false;   ///< the line exceeded kMaxLineBytes and was dropped
  std::size_t length = 0;  ///< the line's length in bytes as received (terminator excluded)
};

class LineFramer {
 public:
  /// Called once per complete line; return false to stop consuming the present chunk (the
  /// rest of the chunk is discarded; used when the connection is being closed).
  using LineSink = std::function<bool(const FramedLine&)>;

  explicit LineFramer(std::size_t max_line_bytes = kMaxLineBytes);

  /// Feed the next bytes of the stream. Calls `sink` for every line that ends in `chunk`.
  /// @return false when the sink asked to stop.
  bool feed(std::string_view chunk, const LineSink& sink);

  /// Bytes of an incomplete line held (or counted, when over-long) so far.
  [[nodiscard]] std::size_t pending_bytes() const noexcept { return pending_length_; }

 private:
  bool end_of_line(const LineSink& sink);

  std::size_t max_line_bytes_;
  std::string buffer_;              // reserved once; never grows beyond max_line_bytes_ + 1
  std::size_t pending_length_ = 0;  // bytes of the present line so far, dropped ones included
  bool dropping_ = false;           // the present line is too long
};

}  // namespace rac::console
