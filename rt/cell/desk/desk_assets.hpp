#pragma once
// The desk's static files (www/: the page, its script and style, the vendored uPlot), read
// into memory once at start. Requests are answered from this table only: no request ever
// reaches the file system, so no path can leave www/.
#include <filesystem>
#include <map>
#include <string>
#include <string_view>

namespace rac::cell::desk {

struct Asset {
  std::string content_type;
  std::string bytes;
};

class DeskAssets {
 public:
  /// Reads every regular file under `www` (symlinks and other files are skipped).
  /// @throw DeskError when `www` is missing or has no index.html.
  static DeskAssets load(const std::filesystem::path& www);
  /// The installed www/ next to the executable (../share/rac/desk/www), else the source tree's.
  /// @throw DeskError when neither exists.
  static std::filesystem::path find_www();

  /// The file for a URL path ("/" is /index.html), or nullptr.
  [[nodiscard]] const Asset* find(std::string_view path) const;
  [[nodiscard]] std::size_t size() const noexcept { return files_.size(); }

 private:
  std::map<std::string, Asset, std::less<>> files_;  // "/index.html" → file
};

}  // namespace rac::cell::desk
