#include "io/console/socket_path.hpp"

#include <cstdlib>
#include <string>

#include "io/console/console_error.hpp"

namespace rac::console {

std::filesystem::path default_socket_path() {
  const char* runtime_dir = std::getenv("XDG_RUNTIME_DIR");
  if (runtime_dir != nullptr && runtime_dir[0] == '/') {
    return std::filesystem::path(runtime_dir) / "rac" / "console.sock";
  }
  return "/run/rac/console.sock";
}

void check_socket_path(const std::filesystem::path& path) {
  const std::string text = path.string();
  if (text.empty()) throw ConsoleError("console socket path is empty");
  if (text.size() > kMaxSocketPathBytes) {
    throw ConsoleError("console socket path '" + text + "' is " + std::to_string(text.size()) +
                       " bytes; a Unix socket path holds at most " +
                       std::to_string(kMaxSocketPathBytes));
  }
}

}  // namespace rac::console
