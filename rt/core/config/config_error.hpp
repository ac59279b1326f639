#pragma once
// The product's one configuration error: a config file, a command-line option or a fault
// specification that is wrong. what() names the file or option, the key or field, what was
// expected and the value found. Programs map it to exit code 2 (bad input), apart from the
// runtime failures they map to 1. It is thrown only at set-up, never on a real-time thread.
#include <stdexcept>

namespace rac::config {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace rac::config
