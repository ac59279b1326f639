#include "io/val/serial_line.hpp"

#include <fcntl.h>
#include <poll.h>
#include <termios.h>
#include <unistd.h>

#include <boost/asio/io_context.hpp>
#include <boost/asio/serial_port.hpp>
#include <boost/system/system_error.hpp>
#include <cerrno>
#include <cstdlib>
#include <cstring>

#include "io/val/val_error.hpp"

namespace rac::val {

struct SerialLine::Impl {
  std::unique_ptr<boost::asio::io_context> io;     // only for lines opened through Asio
  std::unique_ptr<boost::asio::serial_port> port;  // owns fd when set
  int fd = -1;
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

bool is_hangup_errno(int err) noexcept { return err == EIO || err == ENXIO || err == EPIPE; }

}  // namespace

SerialLine::SerialLine(std::unique_ptr<Impl> impl) noexcept : impl_(std::move(impl)) {}
SerialLine::SerialLine(SerialLine&&) noexcept = default;
SerialLine& SerialLine::operator=(SerialLine&&) noexcept = default;
SerialLine::~SerialLine() = default;

SerialLine SerialLine::open(const SerialSettings& s) {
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

IoResult SerialLine::read_some(std::span<std::uint8_t> buffer, rt::Nanos timeout) noexcept {
  if (!is_open()) return {IoStatus::kClosed, 0, EBADF};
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
  std::size_t done = 0;
  while (done < bytes.size()) {
    const ssize_t n = ::write(impl_->fd, bytes.data() + done, bytes.size() - done);
    if (n > 0) {
      done += static_cast<std::size_t>(n);
      continue;
    }
    const int err = errno;
    if (n < 0 && err == EINTR) continue;
    if (n < 0 && err != EAGAIN) {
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
  if (is_open()) ::tcflush(impl_->fd, TCIFLUSH);
}

int SerialLine::native_handle() const noexcept { return impl_ ? impl_->fd : -1; }
bool SerialLine::is_open() const noexcept { return impl_ && impl_->fd >= 0; }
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

}  // namespace rac::val
