#pragma once
// Lines from a child's output pipe, each waited for with a deadline: how a parent follows a
// line protocol (cellsim's `key=value`/`ready`, valsim's control replies) without sleeping.
// Borrows the descriptor; keeps what follows the last full line for the next call.
#include <chrono>
#include <optional>
#include <string>

namespace rac::rt {

class LineReader {
 public:
  /// Reads from `fd` (not owned; it must outlive the reader).
  explicit LineReader(int fd) noexcept : fd_(fd) {}

  /// The next line (without its '\n'), waiting up to `timeout` for it. @return nullopt on
  /// timeout or at the end of the output (ended() tells which).
  /// @throw ProcessError when reading fails.
  std::optional<std::string> next(std::chrono::nanoseconds timeout);
  /// True once the writer closed its end (and every full line was returned).
  [[nodiscard]] bool ended() const noexcept { return ended_; }
  /// What has been read after the last full line; the reader forgets it.
  [[nodiscard]] std::string take_rest();

 private:
  std::optional<std::string> buffered_line();
  int fd_;
  std::string buffer_;
  bool ended_ = false;
};

}  // namespace rac::rt
