#include "rt/cell/config/kb_paths.hpp"

#include <algorithm>

#include "nnc/kb_file.hpp"

namespace rac::cell {
namespace fs = std::filesystem;

fs::path confined_kb_path(const fs::path& kb_dir, const std::string& arg) {
  const fs::path given(arg);
  const auto refuse = [&](const std::string& why) -> fs::path {
    throw KbPathError("knowledge base '" + arg + "': " + why + " (paths are relative to " +
                      kb_dir.string() + ")");
  };
  if (arg.empty() || !given.has_filename()) return refuse("not a file name");
  if (given.is_absolute()) return refuse("an absolute path");
  for (const auto& part : given) {
    if (part == "..") return refuse("'..' is not allowed");
  }
  std::error_code ec;
  const fs::path root = fs::weakly_canonical(kb_dir, ec);
  if (ec) return refuse("the KB directory cannot be resolved: " + ec.message());
  const fs::path resolved = fs::weakly_canonical(root / given, ec);  // follows symlinks
  if (ec) return refuse("cannot be resolved: " + ec.message());
  const auto [root_end, unused] =
      std::mismatch(root.begin(), root.end(), resolved.begin(), resolved.end());
  if (root_end != root.end()) return refuse("leads out of the KB directory (a symlink?)");
  return root / given;
}

void check_kb_save_target(const fs::path& target, bool force) {
  std::error_code ec;
  const auto status = fs::symlink_status(target, ec);
  if (ec || !fs::exists(status)) return;  // a new file
  if (fs::is_symlink(status)) {
    throw KbPathError("kb save " + target.string() + ": a symlink; not written through");
  }
  if (!fs::is_regular_file(status)) {
    throw KbPathError("kb save " + target.string() + ": not a regular file");
  }
  if (force) return;
  try {
    (void)nnc::load_knowledge_base(target);
  } catch (const std::exception&) {
    throw KbPathError("kb save " + target.string() +
                      ": exists and is not a knowledge base; add --force to replace it");
  }
}

}  // namespace rac::cell
