#include "rt/cell/desk/desk_assets.hpp"

#include <fstream>
#include <sstream>

#include "rt/cell/desk/desk_endpoint.hpp"

namespace rac::cell::desk {
namespace {

std::string content_type(const std::filesystem::path& file) {
  const std::string ext = file.extension().string();
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".json") return "application/json";
  if (ext == ".png") return "image/png";
  if (ext == ".svg") return "image/svg+xml";
  return "text/plain; charset=utf-8";  // LICENSE, VERSION
}

std::string read_all(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  std::ostringstream out;
  out << in.rdbuf();
  if (!in && !in.eof()) throw DeskError("desk: cannot read " + file.string());
  return out.str();
}

}  // namespace

DeskAssets DeskAssets::load(const std::filesystem::path& www) {
  if (!std::filesystem::is_directory(www))
    throw DeskError("desk: no page directory " + www.string());
  DeskAssets a;
  for (const auto& entry : std::filesystem::recursive_directory_iterator(www)) {
    if (entry.is_symlink() || !entry.is_regular_file()) continue;
    std::string url(1, '/');  // built up (GCC 12 warns falsely on "/" + string at -O3)
    url += std::filesystem::relative(entry.path(), www).generic_string();
    a.files_[url] = Asset{content_type(entry.path()), read_all(entry.path())};
  }
  if (a.find("/") == nullptr) throw DeskError("desk: " + www.string() + " has no index.html");
  return a;
}

std::filesystem::path DeskAssets::find_www() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) {
    const auto installed = exe.parent_path().parent_path() / "share" / "rac" / "desk" / "www";
    if (std::filesystem::is_directory(installed)) return installed;
  }
  const std::filesystem::path source = RAC_SOURCE_DESK_WWW;
  if (std::filesystem::is_directory(source)) return source;
  throw DeskError("desk: no page files (neither ../share/rac/desk/www next to the executable nor " +
                  source.string() + ")");
}

const Asset* DeskAssets::find(std::string_view path) const {
  if (path == "/") path = "/index.html";
  if (path == "/report") path = "/report.html";
  const auto it = files_.find(path);
  return it == files_.end() ? nullptr : &it->second;
}

}  // namespace rac::cell::desk
