#include "rt/core/config/toml_reader.hpp"

#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstring>
#include <memory>
#include <sstream>

namespace rac::config {
namespace {
std::string show(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}
constexpr std::uintmax_t kMaxConfigBytes = std::uintmax_t{1} << 20;
}  // namespace

std::string describe_value(const toml::node& node) {
  if (const auto* v = node.as_string()) {
    std::string text = v->get().substr(0, 40);
    for (char& c : text) {
      if (c < ' ' || c > '~') c = '?';
    }
    return "string \"" + text + (v->get().size() > 40 ? "...\"" : "\"");
  }
  if (const auto* v = node.as_integer()) return "integer " + std::to_string(v->get());
  if (const auto* v = node.as_floating_point()) return "float " + show(v->get());
  if (const auto* v = node.as_boolean())
    return std::string("boolean ") + (v->get() ? "true" : "false");
  if (node.is_array()) return "an array";
  if (node.is_table()) return "a table";
  return "a date/time";
}

toml::table parse_toml_file(const std::filesystem::path& file) {
  std::error_code ec;
  const auto status = std::filesystem::status(file, ec);
  if (ec || !std::filesystem::exists(status)) throw ConfigError(file.string() + ": no such file");
  if (!std::filesystem::is_regular_file(status)) {
    throw ConfigError(file.string() + ": not a regular file (" +
                      (std::filesystem::is_directory(status) ? "a directory" : "a special file") +
                      "); a config must be a TOML file");
  }
  if (::access(file.c_str(), R_OK) != 0) {
    const int err = errno;
    throw ConfigError(file.string() + ": cannot be read: " + std::strerror(err));
  }
  if (std::filesystem::file_size(file, ec) > kMaxConfigBytes) {
    throw ConfigError(file.string() + ": over " + std::to_string(kMaxConfigBytes) +
                      " bytes; not a config file");
  }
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
  const auto v = n->is_number() ? n->value<double>() : std::nullopt;  // integers convert too
  if (!v) fail(key, "must be a number, got " + describe_value(*n));
  if (!std::isfinite(*v) || *v < min || *v > max) {
    fail(key, "must be " + show(min) + ".." + show(max) + ", got " + show(*v));
  }
  out = *v;
}

void TomlReader::integer(const std::string& key, int& out, int min, int max) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  std::int64_t v = 0;
  integer64(key, v, min, max);
  out = static_cast<int>(v);
}

void TomlReader::integer64(const std::string& key, std::int64_t& out, std::int64_t min,
                           std::int64_t max) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  if (!n->is_integer()) fail(key, "must be a whole number, got " + describe_value(*n));
  const auto v = n->value<std::int64_t>().value_or(0);
  if (v < min || v > max) {
    fail(key, "must be " + std::to_string(min) + ".." + std::to_string(max) + ", got " +
                  std::to_string(v));
  }
  out = v;
}

void TomlReader::boolean(const std::string& key, bool& out) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  if (!n->is_boolean()) fail(key, "must be true or false, got " + describe_value(*n));
  out = n->value<bool>().value_or(out);
}

void TomlReader::text(const std::string& key, std::string& out) {
  const toml::node* n = get(key);
  if (n == nullptr) return;
  if (!n->is_string()) fail(key, "must be a string, got " + describe_value(*n));
  out = n->value<std::string>().value_or(out);
}

TomlReader TomlReader::table(const std::string& key) {
  const toml::node* n = get(key);
  if (n != nullptr && !n->is_table()) {
    fail(key, "must be a table ([" + prefix_ + key + "]), got " + describe_value(*n));
  }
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

}  // namespace rac::config
