#pragma once
// The simulated cell's configuration errors, and the strict TOML readers every sim config
// file goes through (unknown keys, wrong types and out-of-range values are errors that name
// the file, the key and the reason; nothing is silently defaulted except absent keys).
// Setup time only: these allocate and read files.
#include <toml++/toml.h>

#include <filesystem>
#include <initializer_list>
#include <stdexcept>
#include <string>
#include <string_view>

namespace rac::sim {

/// A configuration file or value of the simulated cell is missing or wrong.
class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

namespace config_detail {

/// Parses `path`. @throw ConfigError naming the file, line and column on a syntax error.
toml::table parse_file(const std::filesystem::path& path);
/// Parses `text`; `source` names it in errors. @throw ConfigError
toml::table parse_text(std::string_view text, const std::string& source);

/// Rejects keys of `table` not in `allowed`. @throw ConfigError "<source>: [section] unknown key"
void check_keys(const toml::table& table, std::initializer_list<std::string_view> allowed,
                const std::string& source, std::string_view section);

/// The sub-table `name` of `root`, or an empty table when absent. @throw ConfigError when
/// `name` exists but is not a table.
const toml::table& section(const toml::table& root, std::string_view name,
                           const std::string& source);

/// Reads a number (integer or float) within [min, max]; `fallback` when absent.
/// @throw ConfigError when not a number or out of range.
double number(const toml::table& table, std::string_view key, double fallback, double min,
              double max, const std::string& source, std::string_view section);

/// Reads a string; `fallback` when absent. @throw ConfigError when not a string.
std::string text(const toml::table& table, std::string_view key, std::string_view fallback,
                 const std::string& source, std::string_view section);

/// Reads a boolean; `fallback` when absent. @throw ConfigError when not a boolean.
bool flag(const toml::table& table, std::string_view key, bool fallback, const std::string& source,
          std::string_view section);

}  // namespace config_detail
}  // namespace rac::sim
