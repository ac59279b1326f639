#pragma once
// Where an installed RAC finds its configuration: relative to the running executable, so a
// package unpacked anywhere (dpkg -x, DESTDIR, a prefix) works without the source tree.
//   PREFIX/bin/rac  ->  PREFIX/etc/rac            (cmake --install --prefix PREFIX)
//   ROOT/usr/bin/rac -> ROOT/etc/rac              (the Debian package: /usr/bin, /etc/rac)
// The build tree's executables (BUILD/bin) fall back to the source tree's config/ instead.
#include <filesystem>
#include <optional>
#include <system_error>

namespace rac::cli {

/// The directory of the running executable (empty if /proc is not mounted).
inline std::filesystem::path executable_dir() {
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  return ec ? std::filesystem::path{} : exe.parent_path();
}

/// The installed configuration directory holding `marker` (e.g. "rac.toml", "cell"), if any.
inline std::optional<std::filesystem::path> installed_config_dir(
    const std::filesystem::path& marker) {
  const auto bin = executable_dir();
  if (bin.empty() || bin.filename() != "bin") return std::nullopt;
  const auto prefix = bin.parent_path();
  if (std::filesystem::exists(prefix / "etc" / "rac" / marker)) return prefix / "etc" / "rac";
  // /usr's configuration lives in /etc (the GNU sysconfdir rule), so ROOT/usr -> ROOT/etc.
  const auto system = prefix.parent_path() / "etc" / "rac";
  if (prefix.filename() == "usr" && std::filesystem::exists(system / marker)) return system;
  return std::nullopt;
}

/// True when the running executable is the build tree's (`build_bin_dir`, from CMake).
inline bool running_from(const std::filesystem::path& build_bin_dir) {
  std::error_code ec;
  return std::filesystem::equivalent(executable_dir(), build_bin_dir, ec);
}

}  // namespace rac::cli
