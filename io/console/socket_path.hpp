#pragma once
// Where the console's Unix domain socket lives. The server's configuration and the rac-console
// client share this one default, so they meet without being told.
#include <cstddef>
#include <filesystem>

namespace rac::console {

/// sun_path holds 108 bytes including the terminating NUL, so a path may have 107.
inline constexpr std::size_t kMaxSocketPathBytes = 107;

/// $XDG_RUNTIME_DIR/rac/console.sock when XDG_RUNTIME_DIR is set to an absolute path, else
/// /run/rac/console.sock (the systemd unit's RuntimeDirectory=rac). Reads the environment;
/// call from a non-RT thread.
[[nodiscard]] std::filesystem::path default_socket_path();

/// @throw ConsoleError naming the path when it is empty or longer than kMaxSocketPathBytes.
void check_socket_path(const std::filesystem::path& path);

}  // namespace rac::console
