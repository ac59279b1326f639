#include "io/sim/config_error.hpp"

#include <sstream>

namespace rac::sim::config_detail {
namespace {

std::string where(const std::string& source, std::string_view section, std::string_view key) {
  std::ostringstream out;
  out << source << ": [" << section << "] " << key;
  return out.str();
}

toml::table parse_checked(std::string_view text, const std::string& source) {
  try {
    return toml::parse(text, source);
  } catch (const toml::parse_error& e) {
    std::ostringstream out;
    out << source << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
        << e.description();
    throw ConfigError(out.str());
  }
}

}  // namespace

toml::table parse_file(const std::filesystem::path& path) {
  try {
    return toml::parse_file(path.string());
  } catch (const toml::parse_error& e) {
    std::ostringstream out;
    out << path.string() << ":" << e.source().begin.line << ":" << e.source().begin.column << ": "
        << e.description();
    throw ConfigError(out.str());
  }
}

toml::table parse_text(std::string_view text, const std::string& source) {
  return parse_checked(text, source);
}

void check_keys(const toml::table& table, std::initializer_list<std::string_view> allowed,
                const std::string& source, std::string_view section) {
  for (const auto& [key, value] : table) {
    bool known = false;
    for (const auto name : allowed) known = known || key.str() == name;
    if (!known) throw ConfigError(where(source, section, key.str()) + ": unknown key");
  }
}

const toml::table& section(const toml::table& root, std::string_view name,
                           const std::string& source) {
  static const toml::table kEmpty;
  const auto* node = root.get(name);
  if (node == nullptr) return kEmpty;
  const auto* table = node->as_table();
  if (table == nullptr) throw ConfigError(source + ": [" + std::string(name) + "] is not a table");
  return *table;
}

double number(const toml::table& table, std::string_view key, double fallback, double min,
              double max, const std::string& source, std::string_view section) {
  const auto* node = table.get(key);
  if (node == nullptr) return fallback;
  const auto value = node->value<double>();
  if (!value || (!node->is_integer() && !node->is_floating_point())) {
    throw ConfigError(where(source, section, key) + ": not a number");
  }
  if (!(*value >= min && *value <= max)) {
    std::ostringstream out;
    out << where(source, section, key) << " = " << *value << ": out of range [" << min << ", "
        << max << "]";
    throw ConfigError(out.str());
  }
  return *value;
}

std::string text(const toml::table& table, std::string_view key, std::string_view fallback,
                 const std::string& source, std::string_view section) {
  const auto* node = table.get(key);
  if (node == nullptr) return std::string(fallback);
  const auto value = node->value<std::string>();
  if (!value || !node->is_string()) {
    throw ConfigError(where(source, section, key) + ": not a string");
  }
  return *value;
}

bool flag(const toml::table& table, std::string_view key, bool fallback, const std::string& source,
          std::string_view section) {
  const auto* node = table.get(key);
  if (node == nullptr) return fallback;
  if (!node->is_boolean()) throw ConfigError(where(source, section, key) + ": not a boolean");
  return *node->value<bool>();
}

}  // namespace rac::sim::config_detail
