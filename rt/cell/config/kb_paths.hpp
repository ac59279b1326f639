#pragma once
// Knowledge-base paths given from the console: confined to the configured KB directory.
//
// A console client may name a knowledge base to load or save, but it must not reach any file
// the daemon can read or write: the path is relative to the KB directory, with no ".."
// component, and what it resolves to (symlinks followed) stays inside that directory. A save
// never replaces a file that is not a knowledge base unless the operator says --force, and
// never writes through a symlink.
#include <filesystem>
#include <stdexcept>
#include <string>

namespace rac::cell {

class KbPathError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// `arg` resolved inside `kb_dir`. @throw KbPathError naming `arg` and the rule it breaks.
std::filesystem::path confined_kb_path(const std::filesystem::path& kb_dir, const std::string& arg);

/// Checks that saving to `target` (from confined_kb_path) replaces nothing it should not:
/// a symlink, a non-regular file, or (without `force`) a file that does not load as a
/// knowledge base. @throw KbPathError naming the target.
void check_kb_save_target(const std::filesystem::path& target, bool force);

}  // namespace rac::cell
