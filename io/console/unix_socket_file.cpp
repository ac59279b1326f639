#include "io/console/unix_socket_file.hpp"

#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>

#include "io/console/console_error.hpp"
#include "io/console/socket_path.hpp"

namespace rac::console {
namespace {

enum class Probe : std::uint8_t { kListening, kStale, kGone };

// Try to connect: a live server accepts (or queues) the connection; a stale file refuses it.
Probe probe_socket(const std::string& path) {
  const int fd = ::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0);
  if (fd < 0) throw ConsoleError(with_errno("console: socket()", errno));
  sockaddr_un address{};
  address.sun_family = AF_UNIX;
  std::memcpy(address.sun_path, path.c_str(), path.size() + 1);
  const int rc = ::connect(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address);
  const int err = errno;
  ::close(fd);
  if (rc == 0 || err == EAGAIN) return Probe::kListening;  // EAGAIN: backlog full, but alive
  if (err == ECONNREFUSED) return Probe::kStale;
  if (err == ENOENT) return Probe::kGone;
  throw ConsoleError(with_errno("console socket '" + path + "': cannot probe it", err));
}

void make_parent(const std::filesystem::path& path) {
  const auto parent = path.parent_path();
  if (parent.empty()) return;
  std::error_code ec;
  if (std::filesystem::exists(parent, ec)) return;
  if (!std::filesystem::create_directories(parent, ec) && ec) {
    throw ConsoleError("console socket directory '" + parent.string() + "': " + ec.message());
  }
  std::filesystem::permissions(
      parent, std::filesystem::perms::owner_all | std::filesystem::perms::group_all, ec);
}

}  // namespace

void prepare_socket_path(const std::filesystem::path& path,
                         const std::function<void(std::string_view)>& log) {
  check_socket_path(path);
  make_parent(path);
  struct stat info {};
  if (::lstat(path.c_str(), &info) != 0) {
    const int err = errno;
    if (err == ENOENT) return;
    throw ConsoleError(with_errno("console socket '" + path.string() + "'", err));
  }
  if (!S_ISSOCK(info.st_mode)) {
    throw ConsoleError("console socket '" + path.string() +
                       "': a file that is not a socket is in the way; not removing it");
  }
  switch (probe_socket(path.string())) {
    case Probe::kListening:
      throw ConsoleError("console socket '" + path.string() +
                         "': another server is listening on it");
    case Probe::kStale:
      if (::unlink(path.c_str()) != 0 && errno != ENOENT) {
        throw ConsoleError(
            with_errno("console socket '" + path.string() + "': cannot remove stale file", errno));
      }
      log("console: removed stale socket " + path.string());
      return;
    case Probe::kGone:
      return;
  }
}

SocketFileId finish_socket_file(const std::filesystem::path& path) {
  if (::chmod(path.c_str(), 0660) != 0) {
    throw ConsoleError(with_errno("console socket '" + path.string() + "': chmod 0660", errno));
  }
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    throw ConsoleError(with_errno("console socket '" + path.string() + "': stat", errno));
  }
  return {info.st_dev, info.st_ino};
}

void remove_socket_file(const std::filesystem::path& path, const SocketFileId& id) noexcept {
  struct stat info {};
  if (::lstat(path.c_str(), &info) != 0) return;
  if (info.st_dev == id.device && info.st_ino == id.inode) ::unlink(path.c_str());
}

}  // namespace rac::console
