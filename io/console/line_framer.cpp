#include "io/console/line_framer.hpp"

namespace rac::console {

LineFramer::LineFramer(std::size_t max_line_bytes) : max_line_bytes_(max_line_bytes) {
  buffer_.reserve(max_line_bytes_ + 1);
}

bool LineFramer::feed(std::string_view chunk, const LineSink& sink) {
  for (const char c : chunk) {
    if (c == '\n') {
      if (!end_of_line(sink)) return false;
      continue;
    }
    ++pending_length_;
    if (dropping_) continue;
    // One byte of slack for the '\r' of a "\r\n" terminator.
    if (buffer_.size() >= max_line_bytes_ + 1) {
      dropping_ = true;
      buffer_.clear();
      continue;
    }
    buffer_.push_back(c);
  }
  return true;
}

bool LineFramer::end_of_line(const LineSink& sink) {
  FramedLine line;
  std::string_view text = buffer_;
  std::size_t length = pending_length_;
  if (!text.empty() && text.back() == '\r') {
    text.remove_suffix(1);
    --length;
  }
  line.length = length;
  line.too_long = dropping_ || length > max_line_bytes_;
  if (!line.too_long) line.text = text;
  const bool go_on = sink(line);
  buffer_.clear();
  pending_length_ = 0;
  dropping_ = false;
  return go_on;
}

}  // namespace rac::console
