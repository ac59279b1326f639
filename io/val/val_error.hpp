#pragma once
// Exceptions of the VAL II link (rac::val). Thrown only outside a real-time cycle: at set-up
// (opening a port, parsing a fault specification or a configuration value) and by the
// non-real-time supervisor terminal. Inside the ALTER cycle every failure is a returned code.
#include <stdexcept>
#include <string>

#include "rt/core/config/config_error.hpp"

namespace rac::val {

/// Base of every VAL-link error; what() names the device, field or value and the reason.
class ValError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A message or frame that does not follow io/val/ALTER.md (used where a throw is allowed).
class ProtocolError : public ValError {
 public:
  using ValError::ValError;
};

/// A serial device could not be opened or configured, or a pty pair could not be made.
class SerialError : public ValError {
 public:
  using ValError::ValError;
};

/// The supervisor line failed (timeout, broken line); VAL's own error replies are not thrown.
class SupervisorError : public ValError {
 public:
  using ValError::ValError;
};

/// The process at the other end of the supervisor line is gone (the simulated cell exited or
/// was killed): told apart from a line that is only slow by asking the process itself.
class PeerGoneError : public SupervisorError {
 public:
  using SupervisorError::SupervisorError;
};

/// A bad fault-injection specification or simulator option is the product's one ConfigError
/// (not a ValError: it is bad input, not a failure of the link).
using config::ConfigError;

}  // namespace rac::val
