#pragma once
// Parts for the sim tests, read from the source tree's config/cell (the shipped files are the
// ones under test).
#include <string>

#include "io/sim/parts.hpp"
#include "tests/support/temp_dir.hpp"

namespace rac::sim::test {

inline PartsConfig shipped_parts(const std::string& name) {
  return load_parts(rac::test::source_dir() / "config", name);
}

}  // namespace rac::sim::test
