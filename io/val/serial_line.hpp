#pragma once
// A serial line (real tty or pty) opened once, then read and written synchronously.
//
// Opening uses Boost.Asio's serial_port (device, baud, 8N1, no flow control) and then puts
// the descriptor into raw mode (cfmakeraw: no echo, no line editing, no CR/LF mapping), so
// every byte passes unchanged. After that only the native descriptor is used, with poll() for
// timeouts: read_some() and write_all() are the ALTER thread's whole I/O - no Asio handlers,
// no allocation, no lock. Asio never appears in this header.
//
// Thread rule: open/close on a set-up thread; read_some/write_all from one thread each.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <span>
#include <string>

#include "rt/core/clock.hpp"

namespace rac::val {

struct SerialSettings {
  std::string device;  // e.g. /dev/ttyS1 or a pty slave /dev/pts/N
  int baud = 38400;    // a standard rate: 1200..460800
};

/// Outcome of one I/O call on the line.
enum class IoStatus : std::uint8_t {
  kOk,       // some bytes moved
  kTimeout,  // nothing within the timeout
  kClosed,   // the other end hung up (EOF, POLLHUP, EIO on a pty): the line is broken
  kError,    // another OS error (errno kept in IoResult)
};

struct IoResult {
  IoStatus status = IoStatus::kOk;
  std::size_t bytes = 0;
  int error = 0;  // errno for kError/kClosed when there was one
};

class SerialLine {
 public:
  /// Opens and configures the device. Not RT.
  /// @throw SerialError naming the device and the failing step (open, baud, raw mode).
  static SerialLine open(const SerialSettings& settings);
  /// Adopts an open descriptor (e.g. a pty master); sets it raw and non-blocking.
  /// @throw SerialError when the descriptor is not a terminal.
  static SerialLine adopt(int fd, std::string name);

  SerialLine(SerialLine&&) noexcept;
  SerialLine& operator=(SerialLine&&) noexcept;
  SerialLine(const SerialLine&) = delete;
  SerialLine& operator=(const SerialLine&) = delete;
  ~SerialLine();

  /// Waits up to `timeout` [ns] (0: just look; <0: forever) for bytes, reads what is there.
  /// RT safe: poll() + read() on the native handle.
  [[nodiscard]] IoResult read_some(std::span<std::uint8_t> buffer, rt::Nanos timeout) noexcept;
  /// Writes every byte, waiting in poll() when the line's buffer is full, until `timeout` [ns].
  /// RT safe. kTimeout leaves `bytes` = what was written.
  [[nodiscard]] IoResult write_all(std::span<const std::uint8_t> bytes, rt::Nanos timeout) noexcept;
  /// Discards bytes received but not read (tcflush TCIFLUSH). Not RT.
  void discard_input() noexcept;

  [[nodiscard]] int native_handle() const noexcept;
  [[nodiscard]] bool is_open() const noexcept;
  [[nodiscard]] const std::string& name() const noexcept;
  /// Closes the line (the peer sees a hang-up). Idempotent.
  void close() noexcept;

 private:
  struct Impl;
  explicit SerialLine(std::unique_ptr<Impl> impl) noexcept;
  std::unique_ptr<Impl> impl_;
};

/// A pseudo-terminal pair: the master descriptor stays here, the slave is a path that the
/// other side opens like a serial device. Both ends are set raw at once, so no byte is echoed
/// or translated even before the slave's user configures it.
class PtyPair {
 public:
  /// @throw SerialError on posix_openpt/grantpt/unlockpt/ptsname failure.
  PtyPair();
  PtyPair(PtyPair&&) noexcept;
  PtyPair& operator=(PtyPair&&) = delete;
  PtyPair(const PtyPair&) = delete;
  PtyPair& operator=(const PtyPair&) = delete;
  ~PtyPair();

  [[nodiscard]] const std::string& slave_path() const noexcept { return slave_path_; }
  /// Hands the master over as a SerialLine (this object then owns only the keep-alive slave).
  [[nodiscard]] SerialLine take_master();
  /// Closes the keep-alive slave descriptor: the master then sees a hang-up when the last
  /// user of the slave closes it.
  void release_keepalive() noexcept;

 private:
  int master_ = -1;
  int keepalive_slave_ = -1;  // keeps the master from reading EIO before the slave is opened
  std::string slave_path_;
};

}  // namespace rac::val
