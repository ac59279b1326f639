#pragma once
// The controller's names for the one strict config reader, which lives below both the
// controller and the simulated cell (rt/core/config/toml_reader.hpp) so that every config file,
// the simulators' included, goes through it and fails with the one ConfigError type.
#include "rt/core/config/toml_reader.hpp"

namespace rac::cell {
using config::ConfigError;
using config::describe_value;
using config::parse_toml_file;
using config::TomlReader;
}  // namespace rac::cell
