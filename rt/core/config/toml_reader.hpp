#pragma once
// The one strict reader for every config file of the cell (rac.toml, learning profiles,
// campaigns, and the simulated cell's parts files and cell.toml): every key is checked for
// type and range, every key not consumed is an error ("unknown key"), and every error names
// the file, the dotted key, what was expected and the value found, e.g.
// "config/rac.toml: sensor.filter: must be 0..6, got 9" or
// "campaigns/x.toml: seed: must be a whole number, got string \"one\"". A path that is not a
// regular readable file (a directory, a FIFO, a device) is an error, never an empty config.
#include <toml++/toml.h>

#include <cstdint>
#include <filesystem>
#include <memory>
#include <set>
#include <stdexcept>
#include <string>

#include "rt/core/config/config_error.hpp"

namespace rac::config {

/// "integer 5", "string \"one\"", "float 2.5", "a table", ... (printable, cut at 40 bytes).
std::string describe_value(const toml::node& node);

/// Parses a TOML file. @throw ConfigError "FILE:LINE: reason" on a syntax error, or "FILE: ..."
/// when it is missing, not a regular file, not readable or over 1 MiB.
toml::table parse_toml_file(const std::filesystem::path& file);

class TomlReader {
 public:
  TomlReader(std::filesystem::path file, const toml::table& table, std::string prefix = "");

  /// Each reads `key` into `out` when present (keeps the default otherwise).
  void number(const std::string& key, double& out, double min, double max);
  void integer(const std::string& key, int& out, int min, int max);
  void integer64(const std::string& key, std::int64_t& out, std::int64_t min, std::int64_t max);
  void boolean(const std::string& key, bool& out);
  void text(const std::string& key, std::string& out);
  /// A sub-table reader ("sensor." prefix); an absent table reads as empty.
  TomlReader table(const std::string& key);
  /// Throws for the first key nobody read.
  void reject_unknown_keys() const;
  [[noreturn]] void fail(const std::string& key, const std::string& why) const;
  [[nodiscard]] bool has(const std::string& key) const { return table_.contains(key); }
  /// The node under `key` (marks it read), nullptr when absent: for arrays of tables.
  [[nodiscard]] const toml::node* node(const std::string& key) { return get(key); }
  [[nodiscard]] const std::filesystem::path& file() const noexcept { return file_; }
  [[nodiscard]] const std::string& prefix() const noexcept { return prefix_; }

 private:
  const toml::node* get(const std::string& key);
  std::filesystem::path file_;
  const toml::table& table_;
  std::string prefix_;
  std::set<std::string> read_;
  std::shared_ptr<const toml::table> empty_;
};

}  // namespace rac::config
