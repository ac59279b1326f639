#include "rt/cell/config/toml_reader.hpp"

#include <cmath>
#include <memory>
#include <sstream>

namespace rac::cell {
namespace {
std::string show(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
}  // namespace

toml::table parse_toml_file(const std::filesystem::path& file) {
  if (!std::filesystem::exists(file)) throw ConfigError(file.string() + ": no such file");
  try {
    return toml::parse_file(file.string());
  } catch (const toml::parse_error& e) {
    throw ConfigError(file.string() + ":" + std::to_string(e.source().begin.line) + ": " +
                      std::string(e.description()));
  }
}

TomlReader::TomlReader(std::filesystem::path file, const toml::table& table, std::string prefix)
    : file_(std::move(file)), table_(table), prefix_(std::move(prefix)) {}

void TomlReader::fail(const std::string& key, const std::string& why) const {
  throw ConfigError(file_.string() + ": " + prefix_ + key + ": " + why);
}

const toml::node* TomlReader::get(const std::string& key) {
  read_.insert(key);
  return table_.get(key);
}

void TomlReader::number(const std::string& key, double& out, double min, double max) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  const auto v = n->value<double>();  // integers convert too
  if (!v) fail(key, "must be a number");
  if (!std::isfinite(*v) || *v < min || *v > max) {
    fail(key, "must be " + show(min) + ".." + show(max) + ", got " + show(*v));
  }
  out = *v;
}

void TomlReader::integer(const std::string& key, int& out, int min, int max) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  if (!n->is_integer()) fail(key, "must be a whole number");
  const auto v = n->value<std::int64_t>().value_or(0);
  if (v < min || v > max) {
    fail(key, "must be " + std::to_string(min) + ".." + std::to_string(max) + ", got " + std::to_string(v));
  }
  out = static_cast<int>(v);
}

void TomlReader::boolean(const std::string& key, bool& out) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  if (!n->is_boolean()) fail(key, "must be true or false");
  out = n->value<bool>().value_or(out);
}

void TomlReader::text(const std::string& key, std::string& out) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  if (!n->is_string()) fail(key, "must be a string");
  out = n->value<std::string>().value_or(out);
}

TomlReader TomlReader::table(const std::string& key) {
  const toml::node* n = get(key);
  if (n != nullptr && !n->is_table()) fail(key, "must be a table ([" + prefix_ + key + "])");
  if (n == nullptr) {
    if (!empty_) empty_ = std::make_shared<const toml::table>();
    TomlReader r(file_, *empty_, prefix_ + key + ".");
    r.empty_ = empty_;
    return r;
  }
  return TomlReader(file_, *n->as_table(), prefix_ + key + ".");
}

void TomlReader::reject_unknown_keys() const {
  for (const auto& [k, v] : table_) {
    if (read_.count(std::string(k.str())) == 0) fail(std::string(k.str()), "unknown key");
  }
}

}  // namespace rac::cell
