#pragma once
// Sub-commands of rac-nnc. Each returns the process exit status; malformed input throws
// rac::nnc::FileFormatError / ParameterError, which main() prints as one line and turns
// into exit status 2.
#include <CLI/CLI.hpp>
#include <functional>

namespace rac::nnc::tool {

/// Registers a sub-command on `app`; `run` receives the function to call once parsed.
using Runner = std::function<int()>;

void add_art1(CLI::App& app, Runner& run);
void add_fam(CLI::App& app, Runner& run);
void add_kb(CLI::App& app, Runner& run);
void add_slopes(CLI::App& app, Runner& run);

}  // namespace rac::nnc::tool
