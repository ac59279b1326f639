#pragma once
// Private to the console server: the socket file's life on disk. Called from start()/stop()
// (the caller's thread), blocking file-system calls only.
#include <sys/types.h>

#include <filesystem>
#include <functional>
#include <string_view>

namespace rac::console {

/// Make `path` ready for bind(): check its length, create the parent directory (mode 0770 when
/// we create it), and remove a stale socket file (one nobody accepts connections on).
/// `log` is told about a removed stale socket.
/// @throw ConsoleError when the path is too long, the directory cannot be made, a server is
///        listening on it, or a file that is not a socket is in the way.
void prepare_socket_path(const std::filesystem::path& path,
                         const std::function<void(std::string_view)>& log);

/// Identity of the socket file we bound, so stop() removes only our own.
struct SocketFileId {
  dev_t device = 0;
  ino_t inode = 0;
};

/// chmod 0660 and read the identity. @throw ConsoleError with strerror.
SocketFileId finish_socket_file(const std::filesystem::path& path);

/// Unlink `path` if it is still the file `id` names. Never throws.
void remove_socket_file(const std::filesystem::path& path, const SocketFileId& id) noexcept;

}  // namespace rac::console
