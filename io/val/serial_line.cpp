#include "io/val/serial_line.hpp"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/un.h>
#include <termios.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/serial_port.hpp>
#include <boost/system/system_error.hpp>
#include <cerrno>
#include <cstddef>
#include <cstdlib>
#include <cstring>

#include "io/val/val_error.hpp"

namespace rac::val {

struct SerialLine::Impl {
  std::unique_ptr<boost::asio::io_context> io;     // only for lines opened through Asio
  std::unique_ptr<boost::asio::serial_port> port;  // owns fd when set
  int fd = -1;
  int listen_fd = -1;   // a socket cable's simulator end: the peer connects here
  bool socket = false;  // fd is a stream socket (send with MSG_NOSIGNAL, no termios)
  std::string name;

  ~Impl() { close(); }
  void close() noexcept {
    if (port) {
      boost::system::error_code ec;
      port->close(ec);
      port.reset();
    } else if (fd >= 0) {
      ::close(fd);
    }
    fd = -1;
    if (listen_fd >= 0) ::close(listen_fd);
    listen_fd = -1;
  }
  // A cable's simulator end whose peer hung up: free the place for the next one, as a pty
  // master whose slave is kept open sees no hang-up when its user closes the slave.
  void drop_peer() noexcept {
    if (fd >= 0) ::close(fd);
    fd = -1;
  }
};

namespace {

void make_raw(int fd, const std::string& name) {
  termios tio{};
  if (::tcgetattr(fd, &tio) != 0) {
    const int err = errno;
    throw SerialError(name + ": not a terminal (tcgetattr: " + std::strerror(err) + ")");
  }
  ::cfmakeraw(&tio);
  tio.c_cflag |= CLOCAL | CREAD;
  tio.c_cflag &= ~static_cast<tcflag_t>(CRTSCTS);
  tio.c_cc[VMIN] = 1;
  tio.c_cc[VTIME] = 0;
  if (::tcsetattr(fd, TCSANOW, &tio) != 0) {
    const int err = errno;
    throw SerialError(name + ": cannot set raw mode (tcsetattr: " + std::strerror(err) + ")");
  }
}

// poll() for `events`; timeout in ns (<0 forever). Returns revents, 0 on timeout, -1 on error.
int wait_for(int fd, short events, rt::Nanos timeout) noexcept {
  pollfd p{fd, events, 0};
  int ms = -1;
  if (timeout >= 0) ms = static_cast<int>((timeout + rt::kNanosPerMilli - 1) / rt::kNanosPerMilli);
  for (;;) {
    const int r = ::poll(&p, 1, ms);
    if (r > 0) return p.revents;
    if (r == 0) return 0;
    if (errno != EINTR) return -1;
  }
}

bool is_hangup_errno(int err) noexcept {
  return err == EIO || err == ENXIO || err == EPIPE || err == ECONNRESET;
}

// An abstract-namespace Unix socket address for `name` (no file to clean up).
sockaddr_un abstract_address(const std::string& name, socklen_t& length) {
  sockaddr_un a{};
  a.sun_family = AF_UNIX;
  if (name.empty() || name.size() + 1 > sizeof a.sun_path) {
    throw SerialError("unix:@" + name + ": socket name empty or longer than " +
                      std::to_string(sizeof a.sun_path - 2) + " characters");
  }
  a.sun_path[0] = '\0';
  name.copy(a.sun_path + 1, name.size());
  length = static_cast<socklen_t>(offsetof(sockaddr_un, sun_path) + 1 + name.size());
  return a;
}

constexpr std::string_view kSocketPrefix = "unix:@";

}  // namespace

SerialLine::SerialLine(std::unique_ptr<Impl> impl) noexcept : impl_(std::move(impl)) {}
SerialLine::SerialLine(SerialLine&&) noexcept = default;
SerialLine& SerialLine::operator=(SerialLine&&) noexcept = default;
SerialLine::~SerialLine() = default;

SerialLine SerialLine::open(const SerialSettings& s) {
  if (s.device.rfind(kSocketPrefix, 0) == 0) return connect_socket(s.device);
  using boost::asio::serial_port_base;
  auto impl = std::make_unique<Impl>();
  impl->name = s.device;
  impl->io = std::make_unique<boost::asio::io_context>();
  impl->port = std::make_unique<boost::asio::serial_port>(*impl->io);
  const char* step = "open";
  try {
    impl->port->open(s.device);
    step = "set baud rate";
    impl->port->set_option(serial_port_base::baud_rate(static_cast<unsigned>(s.baud)));
    step = "set 8 data bits";
    impl->port->set_option(serial_port_base::character_size(8));
    step = "set no parity";
    impl->port->set_option(serial_port_base::parity(serial_port_base::parity::none));
    step = "set one stop bit";
    impl->port->set_option(serial_port_base::stop_bits(serial_port_base::stop_bits::one));
    step = "set no flow control";
    impl->port->set_option(serial_port_base::flow_control(serial_port_base::flow_control::none));
  } catch (const boost::system::system_error& e) {
    throw SerialError(s.device + ": cannot " + step + " (" + std::to_string(s.baud) +
                      " baud 8N1): " + e.code().message());
  }
  impl->fd = impl->port->native_handle();
  make_raw(impl->fd, s.device);
  return SerialLine(std::move(impl));
}

SerialLine SerialLine::adopt(int fd, std::string name) {
  auto impl = std::make_unique<Impl>();
  impl->fd = fd;
  impl->name = std::move(name);
  make_raw(fd, impl->name);
  const int flags = ::fcntl(fd, F_GETFL);
  if (flags < 0 || ::fcntl(fd, F_SETFL, flags | O_NONBLOCK) != 0) {
    const int err = errno;
    throw SerialError(impl->name + ": cannot set non-blocking mode: " + std::strerror(err));
  }
  return SerialLine(std::move(impl));
}

SerialLine SerialLine::connect_socket(const std::string& device) {
  socklen_t length = 0;
  const sockaddr_un a = abstract_address(device.substr(kSocketPrefix.size()), length);
  auto impl = std::make_unique<Impl>();
  impl->name = device;
  impl->socket = true;
  impl->fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (impl->fd < 0 || ::connect(impl->fd, reinterpret_cast<const sockaddr*>(&a), length) != 0) {
    const int err = errno;
    throw SerialError(device + ": cannot connect to the simulated cable: " + std::strerror(err));
  }
  const int flags = ::fcntl(impl->fd, F_GETFL);
  if (flags < 0 || ::fcntl(impl->fd, F_SETFL, flags | O_NONBLOCK) != 0) {
    const int err = errno;
    throw SerialError(device + ": cannot set non-blocking mode: " + std::strerror(err));
  }
  return SerialLine(std::move(impl));
}

SerialLine SerialLine::listen_socket(const std::string& socket_name) {
  socklen_t length = 0;
  const sockaddr_un a = abstract_address(socket_name, length);
  auto impl = std::make_unique<Impl>();
  impl->name = std::string(kSocketPrefix) + socket_name;
  impl->socket = true;
  impl->listen_fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
  if (impl->listen_fd < 0 ||
      ::bind(impl->listen_fd, reinterpret_cast<const sockaddr*>(&a), length) != 0 ||
      ::listen(impl->listen_fd, 4) != 0) {
    const int err = errno;
    throw SerialError(impl->name + ": cannot listen: " + std::strerror(err));
  }
  return SerialLine(std::move(impl));
}

bool SerialLine::await_peer(rt::Nanos timeout) noexcept {
  if (impl_->fd >= 0 || impl_->listen_fd < 0) return impl_->fd >= 0;
  if (wait_for(impl_->listen_fd, POLLIN, timeout) <= 0) return false;
  impl_->fd = ::accept4(impl_->listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
  return impl_->fd >= 0;
}

IoResult SerialLine::read_some(std::span<std::uint8_t> buffer, rt::Nanos timeout) noexcept {
  if (!is_open()) return {IoStatus::kClosed, 0, EBADF};
  if (impl_->listen_fd >= 0) return read_cable_end(buffer, timeout);
  return read_fd(buffer, timeout);
}

// The simulator's end of a cable: no peer yet, or one that hung up, reads as silence (the
// pty's behaviour with its slave held open); the next peer to connect takes the place.
IoResult SerialLine::read_cable_end(std::span<std::uint8_t> buffer, rt::Nanos timeout) noexcept {
  const rt::Nanos until = timeout < 0 ? -1 : rt::real_clock().now() + timeout;
  if (!await_peer(timeout)) return {IoStatus::kTimeout, 0, 0};
  const rt::Nanos left = until < 0 ? -1 : std::max<rt::Nanos>(0, until - rt::real_clock().now());
  const IoResult r = read_fd(buffer, left);
  if (r.status != IoStatus::kClosed) return r;
  impl_->drop_peer();
  return {IoStatus::kTimeout, 0, 0};
}

IoResult SerialLine::read_fd(std::span<std::uint8_t> buffer, rt::Nanos timeout) noexcept {
  const int ev = wait_for(impl_->fd, POLLIN, timeout);
  if (ev == 0) return {IoStatus::kTimeout, 0, 0};
  if (ev < 0) return {IoStatus::kError, 0, errno};
  for (;;) {
    const ssize_t n = ::read(impl_->fd, buffer.data(), buffer.size());
    if (n > 0) return {IoStatus::kOk, static_cast<std::size_t>(n), 0};
    if (n == 0) return {IoStatus::kClosed, 0, 0};
    const int err = errno;
    if (err == EINTR) continue;
    if (err == EAGAIN) {
      // POLLHUP without data (the peer closed) or a spurious wake-up.
      if ((ev & (POLLHUP | POLLERR)) != 0) return {IoStatus::kClosed, 0, 0};
      return {IoStatus::kTimeout, 0, 0};
    }
    return {is_hangup_errno(err) ? IoStatus::kClosed : IoStatus::kError, 0, err};
  }
}

IoResult SerialLine::write_all(std::span<const std::uint8_t> bytes, rt::Nanos timeout) noexcept {
  if (!is_open()) return {IoStatus::kClosed, 0, EBADF};
  if (impl_->listen_fd >= 0 && !await_peer(timeout)) return {IoStatus::kTimeout, 0, 0};
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n =
        impl_->socket ? ::send(impl_->fd, bytes.data() + done, bytes.size() - done, MSG_NOSIGNAL)
                      : ::write(impl_->fd, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    const int err = errno;
    if (n < 0 && err == EINTR) continue;
    if (n < 0 && err != EAGAIN) {
      if (impl_->listen_fd >= 0 && is_hangup_errno(err)) {
        impl_->drop_peer();  // the bytes go nowhere, as into a pty nobody reads
        return {IoStatus::kOk, bytes.size(), 0};
      }
      return {is_hangup_errno(err) ? IoStatus::kClosed : IoStatus::kError, done, err};
    }
    const int ev = wait_for(impl_->fd, POLLOUT, timeout);
    if (ev == 0) return {IoStatus::kTimeout, done, 0};
    if (ev < 0) return {IoStatus::kError, done, errno};
    if ((ev & (POLLHUP | POLLERR)) != 0 && (ev & POLLOUT) == 0) return {IoStatus::kClosed, done, 0};
  }
  return {IoStatus::kOk, done, 0};
}

void SerialLine::discard_input() noexcept {
  if (!is_open() || impl_->fd < 0) return;
  if (!impl_->socket) {
    ::tcflush(impl_->fd, TCIFLUSH);
    return;
  }
  std::array<std::uint8_t, 256> sink{};
  while (::recv(impl_->fd, sink.data(), sink.size(), MSG_DONTWAIT) > 0) {
  }
}

int SerialLine::native_handle() const noexcept {
  if (!impl_) return -1;
  // A cable end still waiting for its peer: the listening socket polls readable when it comes.
  return impl_->fd >= 0 ? impl_->fd : impl_->listen_fd;
}
bool SerialLine::is_open() const noexcept {
  return impl_ && (impl_->fd >= 0 || impl_->listen_fd >= 0);
}
const std::string& SerialLine::name() const noexcept {
  static const std::string kNone = "(moved-from line)";
  return impl_ ? impl_->name : kNone;
}
void SerialLine::close() noexcept {
  if (impl_) impl_->close();
}

// ---- PtyPair ----

PtyPair::PtyPair() {
  master_ = ::posix_openpt(O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (master_ < 0) {
    const int err = errno;
    throw SerialError(std::string("posix_openpt: ") + std::strerror(err));
  }
  char name[128];
  if (::grantpt(master_) != 0 || ::unlockpt(master_) != 0 ||
      ::ptsname_r(master_, name, sizeof name) != 0) {
    const int err = errno;
    ::close(master_);
    throw SerialError(std::string("pty set-up (grantpt/unlockpt/ptsname): ") + std::strerror(err));
  }
  slave_path_ = name;
  keepalive_slave_ = ::open(name, O_RDWR | O_NOCTTY | O_NONBLOCK);
  if (keepalive_slave_ < 0) {
    const int err = errno;
    ::close(master_);
    throw SerialError(slave_path_ + ": cannot open pty slave: " + std::strerror(err));
  }
  try {
    make_raw(keepalive_slave_, slave_path_);
  } catch (...) {
    ::close(keepalive_slave_);
    ::close(master_);
    throw;
  }
}

PtyPair::PtyPair(PtyPair&& o) noexcept
    : master_(o.master_),
      keepalive_slave_(o.keepalive_slave_),
      slave_path_(std::move(o.slave_path_)) {
  o.master_ = o.keepalive_slave_ = -1;
}

PtyPair::~PtyPair() {
  if (master_ >= 0) ::close(master_);
  release_keepalive();
}

SerialLine PtyPair::take_master() {
  if (master_ < 0) throw SerialError(slave_path_ + ": pty master already taken");
  const int fd = master_;
  master_ = -1;
  return SerialLine::adopt(fd, "pty master of " + slave_path_);
}

void PtyPair::release_keepalive() noexcept {
  if (keepalive_slave_ >= 0) ::close(keepalive_slave_);
  keepalive_slave_ = -1;
}

// ---- SocketCable ----

SocketCable::SocketCable(const std::string& stem) {
  static std::atomic<unsigned> counter{0};
  const std::string name =
      "rac-" + stem + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter.fetch_add(1));
  end_.emplace(SerialLine::listen_socket(name));
  path_ = end_->name();
}

SerialLine SocketCable::take_end() {
  if (!end_) throw SerialError(path_ + ": the cable's end is already taken");
  SerialLine end = std::move(*end_);
  end_.reset();
  return end;
}

}  // namespace rac::val
