#pragma once
// Strict reading of a TOML table into typed values: every key is checked for type and range,
// every key not consumed is an error ("unknown key"), and every error names the file, the
// dotted key and the reason, e.g. "config/rac.toml: sensor.filter: must be 0..6, got 9".
#include <filesystem>
#include <set>
#include <stdexcept>
#include <string>
#include <toml++/toml.h>

namespace rac::cell {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parses a TOML file. @throw ConfigError "FILE:LINE: reason" on a syntax error or a missing file.
toml::table parse_toml_file(const std::filesystem::path& file);

class TomlReader {
 public:
  TomlReader(std::filesystem::path file, const toml::table& table, std::string prefix = "");

  /// Each reads `key` into `out` when present (keeps the default otherwise).
  void number(const std::string& key, double& out, double min, double max);
  void integer(const std::string& key, int& out, int min, int max);
  void boolean(const std::string& key, bool& out);
  void text(const std::string& key, std::string& out);
  /// A sub-table reader ("sensor." prefix); an absent table reads as empty.
  TomlReader table(const std::string& key);
  /// Throws for the first key nobody read.
  void reject_unknown_keys() const;
  [[noreturn]] void fail(const std::string& key, const std::string& why) const;
  [[nodiscard]] bool has(const std::string& key) const { return table_.contains(key); }

 private:
  const toml::node* get(const std::string& key);
  std::filesystem::path file_;
  const toml::table& table_;
  std::string prefix_;
  std::set<std::string> read_;
  std::shared_ptr<const toml::table> empty_;
};

}  // namespace rac::cell
