#include "io/console/console_server.hpp"

#include <pthread.h>
#include <sys/socket.h>

#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/local/stream_protocol.hpp>
#include <boost/asio/post.hpp>
#include <thread>

#include "io/console/console_error.hpp"
#include "io/console/server_core.hpp"
#include "io/console/session.hpp"
#include "io/console/unix_socket_file.hpp"

namespace rac::console {
namespace {

namespace asio = boost::asio;
using UnixSocket = asio::local::stream_protocol::socket;
using TcpSocket = asio::ip::tcp::socket;

asio::ip::address loopback_address(const TcpListenerConfig& tcp) {
  boost::system::error_code ec;
  auto address = asio::ip::make_address(tcp.address, ec);
  if (ec) throw ConsoleError("console tcp.address '" + tcp.address + "': not an IP address");
  if (!address.is_loopback()) {
    throw ConsoleError("console tcp.address '" + tcp.address +
                       "': not a loopback address; the console listens on loopback only");
  }
  return address;
}

void check_token(const std::string& token) {
  if (token.size() < kMinTokenBytes) {
    throw ConsoleError("console tcp.token: " + std::to_string(token.size()) + " bytes; at least " +
                       std::to_string(kMinTokenBytes) + " are required");
  }
  for (const char c : token) {
    if (c <= ' ' || c > '~') {
      throw ConsoleError("console tcp.token: only printable ASCII without blanks is allowed");
    }
  }
}

void check_config(const ServerConfig& config) {
  if (config.max_clients == 0) throw ConsoleError("console max_clients: must be at least 1");
  if (config.max_emergency == 0) throw ConsoleError("console max_emergency: must be at least 1");
  if (config.emergency_timeout <= 0) {
    throw ConsoleError("console emergency_timeout: must be > 0 ns");
  }
  if (config.idle_timeout <= 0) throw ConsoleError("console idle_timeout: must be > 0 ns");
  if (config.max_output_bytes < 2 * kMaxReplyBytes) {
    throw ConsoleError("console max_output_bytes: " + std::to_string(config.max_output_bytes) +
                       " is below the minimum " + std::to_string(2 * kMaxReplyBytes));
  }
  check_socket_path(config.socket_path);
  if (config.tcp) {
    static_cast<void>(loopback_address(*config.tcp));
    check_token(config.tcp->token);
    if (config.tcp->auth_timeout <= 0) {
      throw ConsoleError("console tcp.auth_timeout: must be > 0 ns");
    }
    if (config.tcp->max_clients == 0 || config.tcp->max_unauthenticated == 0) {
      throw ConsoleError("console tcp.max_clients and tcp.max_unauthenticated: must be >= 1");
    }
  }
}

std::string unix_peer(UnixSocket& socket) {
  ucred cred{};
  socklen_t size = sizeof cred;
  if (::getsockopt(socket.native_handle(), SOL_SOCKET, SO_PEERCRED, &cred, &size) != 0) {
    return "unix";
  }
  return "unix pid " + std::to_string(cred.pid) + " uid " + std::to_string(cred.uid);
}

std::string tcp_peer(TcpSocket& socket) {
  boost::system::error_code ec;
  const auto remote = socket.remote_endpoint(ec);
  if (ec) return "tcp";
  return "tcp " + remote.address().to_string() + ":" + std::to_string(remote.port());
}

}  // namespace

struct ConsoleServer::Impl {
  Impl(ServerConfig config, CommandRegistry registry)
      : core(std::move(config), std::move(registry)),
        unix_acceptor(core.io),
        tcp_acceptor(core.io) {}

  void open_unix();
  void open_tcp();
  template <class Acceptor>
  void accept_next(Acceptor& acceptor, bool needs_auth);
  void close_listeners() noexcept;

  ServerCore core;
  asio::local::stream_protocol::acceptor unix_acceptor;
  asio::ip::tcp::acceptor tcp_acceptor;
  SocketFileId socket_file;
  std::uint16_t tcp_port = 0;
  std::thread thread;
  std::atomic<bool> running{false};
};

void ConsoleServer::Impl::open_unix() {
  const auto& path = core.config.socket_path;
  prepare_socket_path(path, [this](std::string_view line) { core.log(line); });
  const asio::local::stream_protocol::endpoint endpoint(path.string());
  boost::system::error_code ec;
  unix_acceptor.open(endpoint.protocol(), ec);
  if (!ec) unix_acceptor.bind(endpoint, ec);
  if (ec) throw ConsoleError("console socket '" + path.string() + "': bind: " + ec.message());
  socket_file = finish_socket_file(path);
  unix_acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) throw ConsoleError("console socket '" + path.string() + "': listen: " + ec.message());
  core.log("console: listening on " + path.string());
}

void ConsoleServer::Impl::open_tcp() {
  const auto& tcp = *core.config.tcp;
  const asio::ip::tcp::endpoint endpoint(loopback_address(tcp), tcp.port);
  boost::system::error_code ec;
  tcp_acceptor.open(endpoint.protocol(), ec);
  if (!ec) tcp_acceptor.set_option(asio::socket_base::reuse_address(true), ec);
  if (!ec) tcp_acceptor.bind(endpoint, ec);
  if (!ec) tcp_acceptor.listen(asio::socket_base::max_listen_connections, ec);
  if (ec) {
    throw ConsoleError("console tcp " + tcp.address + ":" + std::to_string(tcp.port) + ": " +
                       ec.message());
  }
  tcp_port = tcp_acceptor.local_endpoint().port();
  core.log("console: listening on tcp " + tcp.address + ":" + std::to_string(tcp_port) +
           " (token required)");
}

template <class Acceptor>
void ConsoleServer::Impl::accept_next(Acceptor& acceptor, bool needs_auth) {
  acceptor.async_accept(
      [this, &acceptor, needs_auth](const boost::system::error_code& ec,
                                    typename Acceptor::protocol_type::socket socket) {
        if (ec == asio::error::operation_aborted) return;
        if (!ec) {
          std::string peer;
          if constexpr (std::is_same_v<decltype(socket), UnixSocket>) {
            peer = unix_peer(socket);
          } else {
            peer = tcp_peer(socket);
          }
          auto session = make_session(core, std::move(socket), std::move(peer), needs_auth);
          core.add(session);
          core.log("console: client " + std::to_string(session->id()) + " connected");
          session->start();  // admits it by its kind's limit (session.hpp)
        } else {
          core.log("console: accept failed: " + ec.message());
        }
        accept_next(acceptor, needs_auth);
      });
}

void ConsoleServer::Impl::close_listeners() noexcept {
  boost::system::error_code ignored;
  unix_acceptor.close(ignored);
  tcp_acceptor.close(ignored);
}

ConsoleServer::ConsoleServer(ServerConfig config, CommandRegistry registry) {
  check_config(config);
  impl_ = std::make_unique<Impl>(std::move(config), std::move(registry));
}

ConsoleServer::~ConsoleServer() { stop(); }

void ConsoleServer::start() {
  if (impl_->thread.joinable()) throw ConsoleError("console server started twice");
  try {
    impl_->open_unix();
    if (impl_->core.config.tcp) impl_->open_tcp();
  } catch (...) {
    const bool bound = impl_->unix_acceptor.is_open();
    impl_->close_listeners();
    if (bound) remove_socket_file(impl_->core.config.socket_path, impl_->socket_file);
    throw;
  }
  impl_->accept_next(impl_->unix_acceptor, false);
  if (impl_->tcp_acceptor.is_open()) impl_->accept_next(impl_->tcp_acceptor, true);
  impl_->running = true;
  impl_->thread = std::thread([impl = impl_.get()] {
    ::pthread_setname_np(::pthread_self(), "rac-console");
    try {
      impl->core.io.run();
    } catch (const std::exception& e) {
      impl->core.log(std::string("console: server thread stopped: ") + e.what());
    }
  });
}

void ConsoleServer::stop() noexcept {
  if (!impl_ || !impl_->thread.joinable()) return;
  impl_->running = false;
  // Runs on the server thread: once listeners and sockets are closed, io.run() has no more
  // work and returns.
  asio::post(impl_->core.io, [impl = impl_.get()] {
    impl->close_listeners();
    impl->core.close_all();
  });
  impl_->thread.join();
  remove_socket_file(impl_->core.config.socket_path, impl_->socket_file);
  impl_->core.log("console: stopped");
}

void ConsoleServer::publish_event(std::string_view topic, std::string_view text) {
  if (!impl_->running) return;
  asio::post(impl_->core.io,
             [impl = impl_.get(), topic = std::string(topic), line = format_event(topic, text)] {
               impl->core.broadcast(topic, line);
             });
}

std::uint16_t ConsoleServer::tcp_port() const noexcept { return impl_->tcp_port; }

std::size_t ConsoleServer::client_count() const noexcept {
  return impl_->core.client_count.load(std::memory_order_relaxed);
}

const std::filesystem::path& ConsoleServer::socket_path() const noexcept {
  return impl_->core.config.socket_path;
}

}  // namespace rac::console
