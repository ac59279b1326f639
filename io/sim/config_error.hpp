#pragma once
// The simulated cell's configuration error is the product's one ConfigError: every sim config
// file (parts, cell.toml) goes through the one strict reader, rt/core/config/toml_reader.hpp,
// whose errors name the file, the dotted key, what was expected and the value found.
#include "rt/core/config/toml_reader.hpp"

namespace rac::sim {
using config::ConfigError;
}  // namespace rac::sim
