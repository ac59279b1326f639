#include "io/console/console_error.hpp"

#include <cstring>

namespace rac::console {

std::string with_errno(const std::string& what, int err) {
  return what + ": " + std::strerror(err);
}

}  // namespace rac::console
