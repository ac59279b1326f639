#pragma once
// A serial line (real tty, pty, or a simulator's socket cable) opened once, then read and
// written synchronously.
//
// Opening uses Boost.Asio's serial_port (device, baud, 8N1, no flow control) and then puts
// the descriptor into raw mode (cfmakeraw: no echo, no line editing, no CR/LF mapping), so
// every byte passes unchanged. After that only the native descriptor is used, with poll() for
// timeouts: read_some() and write_all() are the ALTER thread's whole I/O - no Asio handlers,
// no allocation, no lock. Asio never appears in this header.
//
// Thread rule: open/close on a set-up thread; read_some/write_all from one thread each.
//
// Delivery latency (measured on the 6.x development VM, issue 12): a write to a pty, like a
// byte a UART receives, reaches the reader through the tty layer's flip buffer, which Linux
// (since 3.15) always flushes from a kernel worker (tty_flip_buffer_push queues the flush as
// work; kworker/u*, SCHED_OTHER nice 0, on the machines measured). On a
// loaded machine that worker waited 12.2 ms behind ordinary load, on top of vCPU stalls. The
// old per-port low_latency shortcut (flush in the caller's context) is gone, so no tty set-up
// keeps delivery out of that queue; what Linux does allow:
//  - keep the worker's CPUs free of competing load: /sys/devices/virtual/workqueue/cpumask
//    (unbound workers) to the housekeeping CPU, with the load elsewhere, or run the load at a
//    lower weight (nice / SCHED_IDLE / a cgroup) than the kworker;
//  - on a real serial adapter: `setserial /dev/ttyS1 low_latency` still lowers the 8250's
//    receive FIFO trigger / timeout (bytes reach the flip buffer sooner); on PREEMPT_RT give
//    the UART's IRQ thread (irq/NN-ttyS1) SCHED_FIFO above the ALTER thread (chrt -f -p 95),
//    and the unbound kworkers a real-time priority or a CPU without SCHED_OTHER load.
// The development machine is shared, so none of this is set here. The simulators therefore
// use a SocketCable (below) by default, whose bytes never wait for that worker; on a pty
// (`--wire pty`) the simulated VAL reports a reply late in the transport as such
// (val_simulator.hpp), never as the host's.
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>

#include "rt/core/clock.hpp"

namespace rac::val {

struct SerialSettings {
  // e.g. /dev/ttyS1, a pty slave /dev/pts/N, or a simulator's socket cable "unix:@NAME"
  std::string device;
  int baud = 38400;  // a standard rate: 1200..460800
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
  /// The simulator's end of a socket cable (see SocketCable): listens on the abstract Unix
  /// socket `socket_name`; the peer opens "unix:@<socket_name>" with open(). Not RT.
  /// @throw SerialError when the name is taken or too long.
  static SerialLine listen_socket(const std::string& socket_name);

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

  /// The descriptor to poll for input (a cable end without its peer: the listening socket).
  [[nodiscard]] int native_handle() const noexcept;
  [[nodiscard]] bool is_open() const noexcept;
  [[nodiscard]] const std::string& name() const noexcept;
  /// Closes the line (the peer sees a hang-up). Idempotent.
  void close() noexcept;

 private:
  struct Impl;
  explicit SerialLine(std::unique_ptr<Impl> impl) noexcept;
  static SerialLine connect_socket(const std::string& device);
  bool await_peer(rt::Nanos timeout) noexcept;
  IoResult read_cable_end(std::span<std::uint8_t> buffer, rt::Nanos timeout) noexcept;
  IoResult read_fd(std::span<std::uint8_t> buffer, rt::Nanos timeout) noexcept;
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

/// The simulators' cable: a stream socket in place of a pty. A pty's bytes reach their reader
/// through a kernel worker (see the top of this file), which ordinary load can hold for
/// milliseconds: a simulated VAL would then see late replies the host sent in time. A Unix
/// socket's write queues the bytes on the reader and wakes it in the writer's own context, so
/// the simulated wire is as prompt as the two threads at its ends. Same shape as PtyPair: the
/// simulator keeps take_end(), the host opens path() like a device; a peer that hangs up
/// frees the cable for the next one (as a pty slave that is closed and opened again).
class SocketCable {
 public:
  /// Listens on a unique abstract socket (`stem`-pid-counter). @throw SerialError.
  explicit SocketCable(const std::string& stem);
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  /// Hands the simulator's end over as a SerialLine. @throw SerialError when already taken.
  [[nodiscard]] SerialLine take_end();

 private:
  std::optional<SerialLine> end_;
  std::string path_;
};

}  // namespace rac::val
