#pragma once
// The console subsystem's exception: thrown outside any real-time thread, by set-up code
// (registry construction, server start, client connect) when a configuration value, a socket
// path or an OS call is wrong. what() names the value or path and the reason.
#include <stdexcept>
#include <string>

namespace rac::console {

class ConsoleError : public std::runtime_error {
 public:
  explicit ConsoleError(const std::string& what) : std::runtime_error(what) {}
};

/// "<what>: <strerror(err)>" for an OS call that failed with errno value `err`.
[[nodiscard]] std::string with_errno(const std::string& what, int err);

}  // namespace rac::console
